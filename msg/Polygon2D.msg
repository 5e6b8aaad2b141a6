# Simple polygon in a plane frame, counter-clockwise, no repeated closing vertex.
float64[] x                          # [m]
float64[] y                          # [m]
