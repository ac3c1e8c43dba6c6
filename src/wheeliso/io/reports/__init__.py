"""Reports out: ``summary.json``/``summary.md``, the figures, their data and ``report.html``.

Everything here formats results the pipeline computed; nothing here solves.
"""
