# test_doe: designs against textbook tables and the paper's Table 3, study files, and the
# runner end to end with a fake `ft4dem run` (fake_runner) locally and under mpirun.
add_executable(fake_runner fake_runner.cpp)
target_link_libraries(fake_runner PRIVATE ft4dem_warnings tomlplusplus::tomlplusplus
                                          nlohmann_json::nlohmann_json)

add_executable(test_doe design_test.cpp study_test.cpp runner_test.cpp)
target_link_libraries(test_doe PRIVATE ft4dem_doe GTest::gtest_main)
add_dependencies(test_doe ft4dem fake_runner)
find_program(FT4DEM_MPIRUN NAMES mpirun)
target_compile_definitions(test_doe PRIVATE
  TEST_TMP_BASE="${CMAKE_CURRENT_BINARY_DIR}"
  FAKE_RUNNER="$<TARGET_FILE:fake_runner>"
  FT4DEM_EXE="$<TARGET_FILE:ft4dem>"
  MPIRUN="${FT4DEM_MPIRUN}")
gtest_discover_tests(test_doe TEST_PREFIX "" DISCOVERY_TIMEOUT 30)
