# All sources under src/report/ (recursively) form ft4dem_report.
file(GLOB_RECURSE FT4DEM_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ft4dem_report STATIC ${FT4DEM_REPORT_SOURCES})
target_link_libraries(ft4dem_report PUBLIC ft4dem_analysis ft4dem_io)
