# pmpc_perception: point clouds -> elevation map -> steppability, planes, convex regions, SDF,
# torso layer (thesis section 6.3 and Appendix 6.9). No ROS. OpenCV and PCL stay private
# (only .cpp files and the dedicated point-cloud header include them).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL 1.10 REQUIRED COMPONENTS common sample_consensus)
find_package(Threads REQUIRED)  # the SDF's build workers

set(PMPC_PERCEPTION_SOURCES
  perception/src/elevation_map.cpp
  perception/src/png_terrain.cpp
  perception/src/map_filters.cpp
  perception/src/plane_fit.cpp
  perception/src/steppability.cpp
  perception/src/polygon.cpp
  perception/src/planar_region.cpp
  perception/src/ransac_planes.cpp
  perception/src/plane_segmentation.cpp
  perception/src/step_aware_components.cpp
  perception/src/convex_region.cpp
  perception/src/signed_distance_field.cpp
  perception/src/fork_join_workers.cpp
  perception/src/elevation_fusion.cpp
  perception/src/point_cloud_input.cpp
  perception/src/torso_layer.cpp
  perception/src/terrain_model.cpp
  perception/src/footprint_initialization.cpp
  perception/src/region_accuracy.cpp
  perception/src/perception_params.cpp)

pmpc_add_library(pmpc_perception
  SOURCES ${PMPC_PERCEPTION_SOURCES}
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/perception/include>
  PUBLIC_LIBS Eigen3::Eigen pmpc_config
  PRIVATE_LIBS ${OpenCV_LIBS} ${PCL_LIBRARIES} Threads::Threads)
target_include_directories(pmpc_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(pmpc_perception PRIVATE ${PCL_DEFINITIONS})
# sqrt of the (never negative) squared distances without the errno branch: lets the SDF loops
# vectorise. Nothing in this library reads errno.
target_compile_options(pmpc_perception PRIVATE -fno-math-errno)

pmpc_add_gtest(test_perception_map
  SOURCES test/perception/test_elevation_map.cpp
  LIBS pmpc_perception)

pmpc_add_gtest(test_perception_segmentation
  SOURCES test/perception/test_plane_segmentation.cpp
          test/perception/test_step_aware_components.cpp
  LIBS pmpc_perception)

pmpc_add_gtest(test_perception_convex_region
  SOURCES test/perception/test_convex_region.cpp
  LIBS pmpc_perception)

pmpc_add_gtest(test_perception_sdf
  SOURCES test/perception/test_signed_distance_field.cpp
  LIBS pmpc_perception)

pmpc_add_gtest(test_perception_fusion
  SOURCES test/perception/test_elevation_fusion.cpp
  LIBS pmpc_perception ${PCL_LIBRARIES})
if(TARGET test_perception_fusion)
  # The point-cloud front end is the one public header that includes PCL.
  target_include_directories(test_perception_fusion SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(test_perception_fusion PRIVATE ${PCL_DEFINITIONS})
endif()

pmpc_add_gtest(test_perception_terrain_model
  SOURCES test/perception/test_terrain_model.cpp
  LIBS pmpc_perception)

pmpc_add_gtest(test_perception_footprint
  SOURCES test/perception/test_footprint_initialization.cpp
  LIBS pmpc_perception)

list(APPEND PMPC_CLI_SOURCES
  ${PROJECT_SOURCE_DIR}/src/tools/cmd_segment.cpp
  ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_perception.cpp
  ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_sdf.cpp)
list(APPEND PMPC_CLI_LIBRARIES pmpc_perception)

# The perception oracle of the stepping stones (issue 9): the simulated depth sensors walk the
# scenario's path through the closed loop's PerceptionLoop (pmpc_scenario) and the terrain model
# is compared with the true stone faces. pmpc_scenario and the pmpc CLI target are defined by
# later fragments, so this part runs at the end of the top-level directory.
function(pmpc_perception_oracle_targets)
  if(NOT TARGET pmpc_scenario)
    return()
  endif()
  pmpc_add_library(pmpc_perception_walk
    SOURCES ${PROJECT_SOURCE_DIR}/src/tools/perception_walk/stones_perception_walk.cpp
    INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/tools>
    PUBLIC_LIBS pmpc_scenario)
  if(TARGET pmpc)
    target_sources(pmpc PRIVATE ${PROJECT_SOURCE_DIR}/src/tools/cmd_segment_stones.cpp)
    target_link_libraries(pmpc PRIVATE pmpc_perception_walk)
  endif()
  # Every stone along the walk of seed 1 is its own region, inside its true face (ground truth
  # from the scene generator); plus the comparison itself on hand-built regions.
  pmpc_add_gtest(test_perception_stepping_stones
    SOURCES test/perception/test_stepping_stones_perception.cpp
            test/perception/test_region_accuracy.cpp
    LIBS pmpc_perception_walk)
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL pmpc_perception_oracle_targets)
