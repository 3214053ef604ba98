# All sources under src/ft4/ (recursively) form ft4dem_ft4.
file(GLOB_RECURSE FT4DEM_FT4_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ft4dem_ft4 STATIC ${FT4DEM_FT4_SOURCES})
target_link_libraries(ft4dem_ft4 PUBLIC ft4dem_dem)
