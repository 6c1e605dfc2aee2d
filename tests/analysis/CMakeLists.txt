add_executable(test_analysis test_analysis.cpp)
target_include_directories(test_analysis PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
target_link_libraries(test_analysis PRIVATE plumb::sdk GTest::gtest_main)
target_compile_options(test_analysis PRIVATE ${PLUMB_WARNINGS})
target_compile_definitions(test_analysis PRIVATE PLUMB_PLUGIN_PATH="$<TARGET_FILE:plumb>")
add_dependencies(test_analysis plumb)
gtest_discover_tests(test_analysis DISCOVERY_TIMEOUT 60)

# subject01's estimated GRF against its force plates, through the host path
# (markers -> joint centres -> model -> analysis): needs the marker adapters.
add_executable(test_subject01_grf test_subject01_grf.cpp)
target_link_libraries(test_subject01_grf PRIVATE plumb::sdk plumb_io_markers_model plumb_io_markers plumb_io_common
                      GTest::gtest_main)
target_compile_options(test_subject01_grf PRIVATE ${PLUMB_WARNINGS})
target_compile_definitions(test_subject01_grf PRIVATE PLUMB_PLUGIN_PATH="$<TARGET_FILE:plumb>"
                           PLUMB_TEST_DATA_DIR="${PLUMB_TEST_DATA_DIR}")
add_dependencies(test_subject01_grf plumb)
gtest_discover_tests(test_subject01_grf DISCOVERY_TIMEOUT 60)

# Contacts beyond the feet on the bundled BVH clips (kneel, hands on the floor).
add_executable(test_body_contacts test_body_contacts.cpp)
target_link_libraries(test_body_contacts PRIVATE plumb::sdk plumb_io_bvh plumb_io_common GTest::gtest_main)
target_compile_options(test_body_contacts PRIVATE ${PLUMB_WARNINGS})
target_compile_definitions(test_body_contacts PRIVATE PLUMB_PLUGIN_PATH="$<TARGET_FILE:plumb>"
                           PLUMB_TEST_DATA_DIR="${PLUMB_TEST_DATA_DIR}")
add_dependencies(test_body_contacts plumb)
gtest_discover_tests(test_body_contacts DISCOVERY_TIMEOUT 60)

# Looping clips (PLUMB_CLIP_LOOP): the periodic filters (plumb_core) and the
# analysis through the ABI, synthetic cycles and CesiumMan.glb.
add_executable(test_loop_filter test_loop_filter.cpp)
target_link_libraries(test_loop_filter PRIVATE plumb_core GTest::gtest_main)
target_compile_options(test_loop_filter PRIVATE ${PLUMB_WARNINGS})
gtest_discover_tests(test_loop_filter DISCOVERY_TIMEOUT 60)
add_executable(test_loop test_loop.cpp)
target_include_directories(test_loop PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
target_link_libraries(test_loop PRIVATE plumb::sdk plumb_io_gltf plumb_io_common GTest::gtest_main)
target_compile_options(test_loop PRIVATE ${PLUMB_WARNINGS})
target_compile_definitions(test_loop PRIVATE PLUMB_PLUGIN_PATH="$<TARGET_FILE:plumb>"
                           PLUMB_TEST_DATA_DIR="${PLUMB_TEST_DATA_DIR}")
add_dependencies(test_loop plumb)
gtest_discover_tests(test_loop DISCOVERY_TIMEOUT 60)
find_package(nlohmann_json 3 REQUIRED)
add_executable(test_loop_cli test_loop_cli.cpp)
target_link_libraries(test_loop_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_options(test_loop_cli PRIVATE ${PLUMB_WARNINGS})
target_compile_definitions(test_loop_cli PRIVATE PLUMB_CLI="$<TARGET_FILE:plumb_cli>"
                           PLUMB_TEST_DATA_DIR="${PLUMB_TEST_DATA_DIR}")
add_dependencies(test_loop_cli plumb_cli)
gtest_discover_tests(test_loop_cli DISCOVERY_TIMEOUT 60)
