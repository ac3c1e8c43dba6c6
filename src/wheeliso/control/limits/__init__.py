"""Actuator limits and layer placement: voltage demand, the clipped run-up and the
ranking of candidate placements."""
