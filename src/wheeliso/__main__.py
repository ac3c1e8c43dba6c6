"""``python -m wheeliso`` is the ``wheeliso`` command."""

from wheeliso.cli import main

raise SystemExit(main())
