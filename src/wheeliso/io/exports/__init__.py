"""Exports for other tools: Nastran bulk data, MATLAB ``.mat`` and netCDF."""
