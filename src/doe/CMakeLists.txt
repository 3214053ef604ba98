# All sources under src/doe/ (recursively) form ft4dem_doe.
file(GLOB_RECURSE FT4DEM_DOE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ft4dem_doe STATIC ${FT4DEM_DOE_SOURCES})
target_link_libraries(ft4dem_doe PUBLIC ft4dem_core ft4dem_io)
# The MPI study runner (rank 0 hands points to ranks); without MPI the runner is local only.
if(TARGET MPI::MPI_CXX)
  target_link_libraries(ft4dem_doe PUBLIC MPI::MPI_CXX)
  target_compile_definitions(ft4dem_doe PUBLIC FT4DEM_HAVE_MPI)
endif()
