"""``python -m rcmodel``: the ``rcmodel`` command line (:mod:`rcmodel.apps.cli`)."""

import sys

from rcmodel.apps.cli import main

if __name__ == "__main__":
    sys.exit(main())
