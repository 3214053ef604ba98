configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.hpp @ONLY)
add_library(ft4dem_core INTERFACE)
target_include_directories(ft4dem_core INTERFACE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ft4dem_core INTERFACE ft4dem_warnings Eigen3::Eigen)
