"""``python -m limbkin``: the command-line interface (see :mod:`limbkin.cli`)."""

from limbkin.cli import main

raise SystemExit(main())
