"""Flying-qualities criteria as data: the specifications' limit rows, one registry, one
vectorised evaluator, and the chart geometries."""
