# pmpc_config: the one typed YAML loader used by the CLI and the ROS nodes.
pmpc_add_library(pmpc_config
  SOURCES src/config/config_node.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp)

pmpc_add_gtest(test_config
  SOURCES test/config/test_config_node.cpp
  LIBS pmpc_config)
