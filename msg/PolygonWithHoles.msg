# Outer ring plus the holes it encloses, all rings counter-clockwise (pmpc_perception).
Polygon2D outer
Polygon2D[] holes
