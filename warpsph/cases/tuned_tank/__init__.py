"""SPHERIC benchmark 9: a tank of liquid damping the free roll of a pinned body (the anti-roll tank in miniature)."""
