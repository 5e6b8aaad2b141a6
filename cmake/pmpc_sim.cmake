# pmpc_sim: ODE simulation of ANYmal C (bodies from pmpc_model's merged tree), terrain scenes,
# soft contact, sensors, depth rays, lockstep stepping. No ROS. ODE stays out of public headers
# (the world is a pimpl); libpng is private as well.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PMPC_ODE REQUIRED IMPORTED_TARGET ode)
find_package(PNG REQUIRED)

set(PMPC_SIM_SOURCES
  sim_ode/src/soft_contact.cpp
  sim_ode/src/terrain_scene.cpp
  sim_ode/src/terrain_generators.cpp
  sim_ode/src/gray_png.cpp
  sim_ode/src/ode_context.cpp
  sim_ode/src/ode_terrain.cpp
  sim_ode/src/ode_ray.cpp
  sim_ode/src/contact_generator.cpp
  sim_ode/src/depth_sensor.cpp)

pmpc_add_library(pmpc_sim
  SOURCES ${PMPC_SIM_SOURCES}
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sim_ode/include>
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::PMPC_ODE PNG::PNG)

# Tests may use the internal headers (sim_ode/src) to exercise ODE pieces directly.
set(PMPC_SIM_TEST_LIBS pmpc_sim PkgConfig::PMPC_ODE PNG::PNG)

pmpc_add_gtest(test_sim_terrain
  SOURCES test/sim_ode/test_terrain_generators.cpp test/sim_ode/test_soft_contact.cpp
  LIBS ${PMPC_SIM_TEST_LIBS})
pmpc_add_gtest(test_sim_contact
  SOURCES test/sim_ode/test_depth_sensor.cpp test/sim_ode/test_friction_incline.cpp
  LIBS ${PMPC_SIM_TEST_LIBS})
# The robot world needs pmpc_model's merged tree (and urdfdom for the collision shapes).
if(TARGET pmpc_model)
  find_package(urdfdom REQUIRED)
  target_sources(pmpc_sim PRIVATE
    sim_ode/src/sim_config.cpp
    sim_ode/src/robot_collision_shapes.cpp
    sim_ode/src/sim_world.cpp
    sim_ode/src/stand_controller.cpp
    sim_ode/src/anymal_sim.cpp
    sim_ode/src/sim_config_loader.cpp)
  target_link_libraries(pmpc_sim PUBLIC pmpc_model PRIVATE pmpc_config ${urdfdom_LIBRARIES})
  target_include_directories(pmpc_sim SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  pmpc_add_gtest(test_sim_world
    SOURCES test/sim_ode/test_sim_world.cpp test/sim_ode/test_sim_config.cpp
            test/sim_ode/test_sim_disturbances.cpp
    LIBS ${PMPC_SIM_TEST_LIBS} pmpc_model pmpc_config)

  # `pmpc scenario stand` lives in cmd_scenario.cpp (pmpc_scenario fragment).
  list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_sim.cpp)
  list(APPEND PMPC_CLI_LIBRARIES pmpc_sim pmpc_model)
endif()

foreach(test_target test_sim_terrain test_sim_contact test_sim_world)
  if(TARGET ${test_target})
    target_include_directories(${test_target} PRIVATE ${PROJECT_SOURCE_DIR}/sim_ode/src)
  endif()
endforeach()
