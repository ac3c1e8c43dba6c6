"""Analyses consuming a :class:`~wheeliso.models.system.SecondOrderSystem`."""
