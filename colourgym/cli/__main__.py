"""``python -m colourgym.cli``: the ``colourgym`` command line."""

import sys

from colourgym.cli._main import main

if __name__ == "__main__":
    sys.exit(main())
