# pmpc_model: URDF -> floating-base tree; kinematics, Jacobians, CRBA, RNEA, torso dynamics
# (thesis eqs. (6.7)-(6.8)) and their derivatives.
find_package(urdfdom REQUIRED)

pmpc_add_library(pmpc_model
  SOURCES
    src/model/data.cpp
    src/model/dynamics.cpp
    src/model/euler_zyx.cpp
    src/model/frame_derivatives.cpp
    src/model/kinematics.cpp
    src/model/model.cpp
    src/model/rigid_inertia.cpp
    src/model/robot_description.cpp
    src/model/torso_dynamics.cpp
    src/model/urdf_model_builder.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS pmpc_config ${urdfdom_LIBRARIES})
target_include_directories(pmpc_model SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})


pmpc_add_gtest(test_model
  SOURCES
    test/model/test_urdf_model_builder.cpp
    test/model/test_pinocchio_fixtures.cpp
    test/model/test_dynamics_identities.cpp
    test/model/test_derivatives.cpp
    test/model/test_no_allocation.cpp
  LIBS pmpc_model pmpc_config nlohmann_json::nlohmann_json)

list(APPEND PMPC_CLI_SOURCES
  ${PROJECT_SOURCE_DIR}/src/tools/cmd_model.cpp
  ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_model.cpp)
list(APPEND PMPC_CLI_LIBRARIES pmpc_model)
