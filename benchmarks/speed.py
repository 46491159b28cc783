"""Speed benchmark (issue 5): same as `pacro benchmark speed --workers 2`.

Run: python benchmarks/speed.py
"""

import sys

from pacro.cli import main

if __name__ == "__main__":
    sys.exit(main(["benchmark", "speed", "--workers", "2", *sys.argv[1:]]))
