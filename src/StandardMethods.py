#!/usr/bin/env python3
"""The standard allocation and vote services of one robot in one process:
StandardMethods.py <robot>. The same services as Allocate.py and Vote.py together."""
import sys

from bite.ros.nodes.services_node import serve_standard_methods

if __name__ == "__main__":
    sys.exit(serve_standard_methods(sys.argv))
