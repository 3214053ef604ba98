# All sources under src/dem/ (recursively) form ft4dem_dem.
file(GLOB_RECURSE FT4DEM_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ft4dem_dem STATIC ${FT4DEM_DEM_SOURCES})
target_link_libraries(ft4dem_dem PUBLIC ft4dem_core ft4dem_io OpenMP::OpenMP_CXX)
