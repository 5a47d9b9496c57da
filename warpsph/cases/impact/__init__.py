"""SPHERIC benchmark 10: a rolling tank's wall pressure at the sloshing impacts (a measured roll drives the tank)."""
