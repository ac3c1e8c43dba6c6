"""``python -m wheeliso.cli``: the ``wheeliso`` command."""

from wheeliso.cli import command

raise SystemExit(command())
