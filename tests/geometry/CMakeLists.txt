file(GLOB FT4DEM_GEOMETRY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(test_geometry ${FT4DEM_GEOMETRY_TESTS})
target_link_libraries(test_geometry PRIVATE ft4dem_ft4 ft4dem_dem ft4dem_warnings GTest::gtest_main)
target_compile_definitions(test_geometry PRIVATE
  TEST_TMP_BASE="${CMAKE_CURRENT_BINARY_DIR}"
  FT4DEM_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")
gtest_discover_tests(test_geometry)
