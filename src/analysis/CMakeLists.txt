# All sources under src/analysis/ (recursively) form ft4dem_analysis.
# The statistics layer reads result tables only: it links no engine library and includes no dem/ header.
file(GLOB_RECURSE FT4DEM_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ft4dem_analysis STATIC ${FT4DEM_ANALYSIS_SOURCES})
target_link_libraries(ft4dem_analysis PUBLIC ft4dem_core Eigen3::Eigen Boost::boost
                                             nlohmann_json::nlohmann_json)
