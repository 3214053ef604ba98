add_executable(test_core vec3_test.cpp rng_test.cpp config_test.cpp memory_test.cpp)
target_link_libraries(test_core PRIVATE ft4dem_core ft4dem_io GTest::gtest_main)
target_compile_definitions(test_core PRIVATE TEST_TMP_BASE="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(test_core)
