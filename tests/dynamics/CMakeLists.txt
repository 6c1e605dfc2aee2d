# Dynamics (SPEC §2.6): Newton–Euler inverse dynamics, ground reaction, the
# MJCF writer and the MuJoCo cross-check. Links plumb_core for the internal
# functions. The cross-check needs libmujoco (Debian: libmujoco-dev); without
# it that test reports itself skipped.
add_executable(test_dynamics
  test_inverse_dynamics.cpp
  test_ground_reaction.cpp
  test_mjcf.cpp
  test_mujoco.cpp
  test_realtime.cpp
  test_conventions.cpp
  ${CMAKE_SOURCE_DIR}/tests/abi/alloc_hooks.cpp)
target_include_directories(test_dynamics PRIVATE ${CMAKE_SOURCE_DIR}/tests/common ${CMAKE_SOURCE_DIR}/tests/abi)
target_link_libraries(test_dynamics PRIVATE plumb_core plumb_io_mjcf plumb_io_bvh GTest::gtest_main)
target_compile_options(test_dynamics PRIVATE ${PLUMB_WARNINGS})
target_compile_definitions(test_dynamics PRIVATE
  PLUMB_BVH_TEST_DATA="${PLUMB_TEST_DATA_DIR}/bvh"
  PLUMB_PLUGIN_PATH="$<TARGET_FILE:plumb>")
add_dependencies(test_dynamics plumb)

find_library(MUJOCO_LIB mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(MUJOCO_LIB AND MUJOCO_INCLUDE_DIR)
  target_include_directories(test_dynamics SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(test_dynamics PRIVATE ${MUJOCO_LIB})
  target_compile_definitions(test_dynamics PRIVATE PLUMB_HAVE_MUJOCO=1)
else()
  message(STATUS "libmujoco not found: the MuJoCo cross-check in test_dynamics is skipped")
endif()
gtest_discover_tests(test_dynamics DISCOVERY_TIMEOUT 60)
