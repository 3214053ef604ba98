# test_calibrate: the Gaussian process (gradient, LOO, recovery of a known function and noise),
# the MCMC diagnostics, the posterior's coverage over seeded replicates of a known smooth
# function with Gaussian noise, ridges, and the `calibrate` command through the study runner
# with calib_fake_runner standing in for `ft4dem run` (kill/resume, array tasks, MPI, Eq. 14).
add_executable(calib_fake_runner calib_fake_runner.cpp)
target_link_libraries(calib_fake_runner PRIVATE ft4dem_calibrate ft4dem_warnings tomlplusplus::tomlplusplus)

file(GLOB FT4DEM_CALIBRATE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(test_calibrate ${FT4DEM_CALIBRATE_TEST_SOURCES})
target_link_libraries(test_calibrate PRIVATE ft4dem_calibrate ft4dem_ft4 GTest::gtest_main)
add_dependencies(test_calibrate ft4dem calib_fake_runner)
find_program(FT4DEM_MPIRUN NAMES mpirun)
target_compile_definitions(test_calibrate PRIVATE
  TEST_TMP_BASE="${CMAKE_CURRENT_BINARY_DIR}"
  FT4DEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FT4DEM_EXE="$<TARGET_FILE:ft4dem>"
  CALIB_FAKE_RUNNER="$<TARGET_FILE:calib_fake_runner>"
  MPIRUN="${FT4DEM_MPIRUN}")
gtest_discover_tests(test_calibrate TEST_PREFIX "" DISCOVERY_TIMEOUT 30)
