"""``python -m waterbench``: the same command line as the ``waterbench`` script."""

import sys

from waterbench.cli import main

sys.exit(main())
