"""Planners that steer the same robot: map-knowing ones (mapped) and map-free ones (replanner, TangentBug)."""
