#!/usr/bin/env python3
"""The standard vote service of one robot: Vote.py <robot>."""
import sys

from bite.ros.nodes.services_node import serve_votes

if __name__ == "__main__":
    sys.exit(serve_votes(sys.argv))
