"""``python -m paratrooper``: the command line (:func:`paratrooper.cli.main.main`, which installs the stop signals first)."""

import sys

from paratrooper.cli.main import main

if __name__ == "__main__":
    sys.exit(main())
