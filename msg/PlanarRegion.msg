# One segmented steppable plane (thesis section 6.3.2, pmpc_perception PlanarRegion).
# The plane frame has its origin at the centroid of the region's cells, z along the plane normal,
# x along the projection of world x; the polygons are 2D in that frame.
geometry_msgs/Pose plane_pose        # plane frame in the header frame
geometry_msgs/Vector3 normal         # unit normal, header frame, z > 0
float64 offset                       # plane: normal . p = offset [m]
float64 normal_std                   # sigma_n of the region's cells [m]
int32 cell_count
PolygonWithHoles boundary            # contour of the region's cells
PolygonWithHoles shrunk_boundary     # boundary shrunk by the margin (== boundary if too small)
bool margin_applied
