# One processed terrain snapshot (pmpc_perception TerrainModel without the SDF, which the
# consumer builds over the box it needs from sdf_elevation, section 6.3.3).
#
# Grid: square cells of side `resolution`, rows along the header frame's x, columns along y; cell
# (0, 0) has its lower corner at (origin_x, origin_y). Layers are row-major, rows * cols values;
# NaN = no data.
std_msgs/Header header               # frame_id: world frame; stamp: newest point cloud fused
uint32 cloud_count                   # point clouds fused into the map since the node started
float64 resolution                   # [m]
uint32 rows
uint32 cols
float64 origin_x                     # [m]
float64 origin_y                     # [m]
float32[] elevation                  # inpainted + median filtered [m]
float32[] steppability               # 0 / 1 after segmentation
float32[] region_labels              # index into regions, -1 for none
float32[] torso_height               # torso reference layer [m] (6.3.4)
float32[] sdf_elevation              # non-steppable cells raised and dilated [m] (6.3.3)
PlanarRegion[] regions
