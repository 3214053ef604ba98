find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per part: tests/<part>/*.cpp -> test_<part>.
file(GLOB FT4DEM_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${FT4DEM_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
