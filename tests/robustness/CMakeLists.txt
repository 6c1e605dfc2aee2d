# Hostile input, through the ABI as a host calls it and through the readers:
# each case gives a clear status or InputError, the validator recovers after
# bad frames, and nothing crashes (docs/robustness.md).
add_executable(test_robustness test_hostile_pose.cpp test_hostile_skeleton.cpp test_hostile_files.cpp
               test_hostile_json.cpp test_hostile_trc.cpp)
target_include_directories(test_robustness PRIVATE ${CMAKE_SOURCE_DIR}/tests/abi)
target_link_libraries(test_robustness PRIVATE plumb::sdk plumb_io_common plumb_io_bvh plumb_io_markers
                      plumb_io_gltf plumb_io_markers_model GTest::gtest_main)
target_compile_options(test_robustness PRIVATE ${PLUMB_WARNINGS})
target_compile_definitions(test_robustness PRIVATE PLUMB_PLUGIN_PATH="$<TARGET_FILE:plumb>"
                           PLUMB_TEST_DATA_DIR="${PLUMB_TEST_DATA_DIR}")
add_dependencies(test_robustness plumb)
gtest_discover_tests(test_robustness TEST_PREFIX "robustness." DISCOVERY_TIMEOUT 60)
