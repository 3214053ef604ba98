add_executable(test_ft4 bed_test.cpp compressibility_test.cpp config_test.cpp fault_test.cpp programme_test.cpp run_test.cpp shear_test.cpp study_test.cpp)
target_link_libraries(test_ft4 PRIVATE ft4dem_ft4 GTest::gtest_main)
add_dependencies(test_ft4 ft4dem)
target_compile_definitions(test_ft4 PRIVATE
  FT4DEM_BINARY="$<TARGET_FILE:ft4dem>"
  FT4DEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TEST_TMP_BASE="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(test_ft4 PROPERTIES TIMEOUT 600)
