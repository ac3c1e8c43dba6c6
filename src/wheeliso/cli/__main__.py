"""``python -m wheeliso.cli``: the ``wheeliso`` command."""

from wheeliso.cli import main

raise SystemExit(main())
