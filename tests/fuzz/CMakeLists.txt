# Fuzz targets of every reader of outside data (docs/fuzzing.md). fuzz_<t>.cpp defines
# LLVMFuzzerTestOneInput. In every build, fuzz_<t>_replay runs it on each file of corpus/<t>/
# (CTest FuzzReplay.<t>): the corpus and every input that ever crashed are ordinary tests.
# With FT4DEM_FUZZ (clang), fuzz_<t> is the libFuzzer binary that `make fuzz` runs.
set(FT4DEM_FUZZ_TARGETS config csv stl particle_table state_file)
set(FT4DEM_FUZZ_LIBS_config ft4dem_ft4 ft4dem_doe ft4dem_calibrate)
set(FT4DEM_FUZZ_LIBS_csv ft4dem_analysis ft4dem_doe)
set(FT4DEM_FUZZ_LIBS_stl ft4dem_dem)
set(FT4DEM_FUZZ_LIBS_particle_table ft4dem_io)
set(FT4DEM_FUZZ_LIBS_state_file ft4dem_ft4)
foreach(t ${FT4DEM_FUZZ_TARGETS})
  add_executable(fuzz_${t}_replay fuzz_${t}.cpp replay_main.cpp)
  target_link_libraries(fuzz_${t}_replay PRIVATE ${FT4DEM_FUZZ_LIBS_${t}} ft4dem_warnings)
  add_test(NAME FuzzReplay.${t}
           COMMAND fuzz_${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(FuzzReplay.${t} PROPERTIES LABELS fuzz TIMEOUT 300)
  if(FT4DEM_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${FT4DEM_FUZZ_LIBS_${t}} ft4dem_warnings)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

# The state_file seeds are of the current state-file layout (write_state_seeds.cpp; `make
# fuzz-seeds` rewrites them).
add_executable(fuzz_state_seeds write_state_seeds.cpp)
target_link_libraries(fuzz_state_seeds PRIVATE ft4dem_ft4 ft4dem_warnings)
add_test(NAME FuzzSeeds.state_file
         COMMAND fuzz_state_seeds --check ${CMAKE_CURRENT_SOURCE_DIR}/corpus/state_file)
set_tests_properties(FuzzSeeds.state_file PROPERTIES LABELS fuzz TIMEOUT 300)
