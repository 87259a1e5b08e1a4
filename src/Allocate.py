#!/usr/bin/env python3
"""The standard allocation services of one robot: Allocate.py <robot>."""
import sys

from bite.ros.nodes.services_node import serve_allocations

if __name__ == "__main__":
    sys.exit(serve_allocations(sys.argv))
