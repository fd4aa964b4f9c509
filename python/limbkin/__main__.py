"""``python -m limbkin``: the command-line interface (see :mod:`limbkin.cli`)."""

from limbkin.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
