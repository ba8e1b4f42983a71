"""``python -m impedance.cli``: the ``impedance`` command."""

import sys

from .parser import main

if __name__ == "__main__":  # not when a worker process re-imports the main module
    sys.exit(main())
