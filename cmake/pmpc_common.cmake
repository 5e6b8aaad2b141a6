# Shared helpers for every target of this package.

# Installed binaries find our shared libraries without sourcing a setup file
# (install/perceptive_mpc/lib/perceptive_mpc/pmpc runs as is).
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/${CATKIN_GLOBAL_LIB_DESTINATION}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)

# Generated header with the paths the code needs at run time (robot description, config, fixtures).
set(PMPC_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated_include)
configure_file(${PROJECT_SOURCE_DIR}/cmake/pmpc_paths.h.in
               ${PMPC_GENERATED_INCLUDE_DIR}/perceptive_mpc/pmpc_paths.h @ONLY)

# Warnings as errors for our own targets only (never for Debian's headers, pulled in as SYSTEM).
# No -Wnull-dereference: at -O2 GCC 12 reports false positives from inside Eigen's allocators.
function(pmpc_strict_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
                                           -Wformat=2 -Werror)
endfunction()

# pmpc_add_library(<name> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...] [INCLUDE_DIRS ...])
# A library of this package: our include/ plus the generated paths header, strict warnings.
function(pmpc_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS;INCLUDE_DIRS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PMPC_GENERATED_INCLUDE_DIR}>
    ${ARG_INCLUDE_DIRS})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  pmpc_strict_warnings(${name})
  install(TARGETS ${name}
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

# pmpc_add_gtest(<name> SOURCES ... LIBS ...)
# A GoogleTest executable run by `colcon test` (catkin writes JUnit XML that `make test` judges).
function(pmpc_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT CATKIN_ENABLE_TESTING)
    return()
  endif()
  catkin_add_gtest(${name} ${ARG_SOURCES} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET ${name})
    # Debian's catkin links gtest without its main().
    target_link_libraries(${name} ${ARG_LIBS} gtest_main)
    target_include_directories(${name} PRIVATE ${PMPC_GENERATED_INCLUDE_DIR})
    pmpc_strict_warnings(${name})
  endif()
endfunction()

# Sources and libraries of the `pmpc` CLI: each library fragment appends its commands here.
set(PMPC_CLI_SOURCES "")
set(PMPC_CLI_LIBRARIES "")
