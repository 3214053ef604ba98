file(GLOB FT4DEM_ANALYSIS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_analysis ${FT4DEM_ANALYSIS_TEST_SOURCES})
target_link_libraries(test_analysis PRIVATE ft4dem_analysis GTest::gtest_main)
target_compile_definitions(test_analysis PRIVATE
  TEST_TMP_BASE="${CMAKE_CURRENT_BINARY_DIR}"
  FT4DEM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(test_analysis)
