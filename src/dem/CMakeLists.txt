# All sources under src/dem/ (recursively) form ft4dem_dem.
file(GLOB_RECURSE FT4DEM_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ft4dem_dem STATIC ${FT4DEM_DEM_SOURCES})
target_link_libraries(ft4dem_dem PUBLIC ft4dem_core ft4dem_io OpenMP::OpenMP_CXX)
# sqrt as one instruction, without the branch that sets errno for a negative argument (the
# engine never reads errno): IEEE sqrt is exactly rounded either way, so results do not change,
# and repeated square roots of one operand are computed once (BENCHMARKS.md, "Levers").
target_compile_options(ft4dem_dem PRIVATE -fno-math-errno)
