"""``python -m wheeliso`` is the ``wheeliso`` command."""

from wheeliso.cli import command

raise SystemExit(command())
