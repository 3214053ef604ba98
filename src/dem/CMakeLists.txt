# All sources under src/dem/ (recursively) form ft4dem_dem.
file(GLOB_RECURSE FT4DEM_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FT4DEM_DEM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/pair_loop_avx2.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/pair_loop_avx512.cpp)
# The pair loop at four lanes, built for AVX2 (no FMA) and taken only on processors that have it
# (pair_loop.hpp). Its object must define no function but its own: a shared inline function
# built for AVX2 there could be the copy the linker keeps for everyone (the test
# DemBuild.Avx2ObjectDefinesOnlyItsOwnFunctions checks the symbols).
add_library(ft4dem_dem_avx2 OBJECT pair_loop_avx2.cpp)
target_link_libraries(ft4dem_dem_avx2 PRIVATE ft4dem_core ft4dem_io ft4dem_warnings)
target_compile_options(ft4dem_dem_avx2 PRIVATE -mavx2 -mno-fma -fno-math-errno)
# The pair loop at eight lanes, built for AVX-512 F the same way (the same test checks its
# symbols). AVX-512 F has its own fused multiply-adds, which -mno-fma does not remove (and with
# clang -mno-fma turns AVX-512 off): no multiply and add is contracted into one instead.
add_library(ft4dem_dem_avx512 OBJECT pair_loop_avx512.cpp)
target_link_libraries(ft4dem_dem_avx512 PRIVATE ft4dem_core ft4dem_io ft4dem_warnings)
target_compile_options(ft4dem_dem_avx512 PRIVATE -mavx2 -mavx512f -ffp-contract=off
                                                 -fno-math-errno)
add_library(ft4dem_dem STATIC ${FT4DEM_DEM_SOURCES} $<TARGET_OBJECTS:ft4dem_dem_avx2>
                              $<TARGET_OBJECTS:ft4dem_dem_avx512>)
target_link_libraries(ft4dem_dem PUBLIC ft4dem_core ft4dem_io OpenMP::OpenMP_CXX)
# sqrt as one instruction, without the branch that sets errno for a negative argument (the
# engine never reads errno): IEEE sqrt is exactly rounded either way, so results do not change,
# and repeated square roots of one operand are computed once (BENCHMARKS.md, "Levers").
target_compile_options(ft4dem_dem PRIVATE -fno-math-errno)
