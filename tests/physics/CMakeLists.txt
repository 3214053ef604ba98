# Physics verification of the DEM engine: analytic single-contact results (Chung & Ooi 2011
# benchmarks, sliding-to-rolling, rolling resistance, cohesion), conservation, neighbour search,
# meshes, determinism and error reporting. Suites are named Physics* (ctest -R Physics).
file(GLOB FT4DEM_PHYSICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(test_physics ${FT4DEM_PHYSICS_TESTS})
target_link_libraries(test_physics PRIVATE ft4dem_dem ft4dem_warnings GTest::gtest_main)
target_compile_definitions(test_physics PRIVATE
  TEST_TMP_BASE="${CMAKE_CURRENT_BINARY_DIR}"
  FT4DEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_physics DISCOVERY_TIMEOUT 60)
add_test(NAME DemBuild.Avx2ObjectDefinesOnlyItsOwnFunctions
  COMMAND ${CMAKE_COMMAND}
          "-DOBJECTS=$<TARGET_OBJECTS:ft4dem_dem_avx2>;$<TARGET_OBJECTS:ft4dem_dem_avx512>"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_avx2_symbols.cmake)
