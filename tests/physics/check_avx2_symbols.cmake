# The AVX2 and AVX-512 objects of the engine (src/dem/pair_loop_avx2.cpp, pair_loop_avx512.cpp)
# may define no function but the four- and eight-lane pair loops' and the wall law's own: any
# other (a weak copy of an inline function shared with the rest of the engine) could be the copy
# the linker keeps for every caller, and run AVX2 or AVX-512 instructions on a processor without
# them. Run by ctest with OBJECTS = the object file(s).
execute_process(COMMAND nm --defined-only ${OBJECTS} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${OBJECTS}")
endif()
string(REPLACE "\n" ";" lines "${out}")
set(own 0)
foreach(line IN LISTS lines)
  # Global, weak and unique symbols (T, W, V, u): those another object may share.
  if(line MATCHES "^[0-9a-f]+ [TWVu] (.*)$")
    set(sym "${CMAKE_MATCH_1}")
    if(sym MATCHES "15pair_range_avx2I|17pair_range_avx512I|10pair_rangeILi[48]E|15wall_range_avx2I|10wall_rangeILi4E")
      math(EXPR own "${own} + 1")
    else()
      message(SEND_ERROR "an AVX2 or AVX-512 object defines a shared symbol: ${sym}")
    endif()
  endif()
endforeach()
if(own EQUAL 0)
  message(FATAL_ERROR "the objects define no pair_range_avx2: are they the right files?")
endif()
message(STATUS "${own} symbols, all the four- and eight-lane loops'")
# Nor may they hold a fused multiply-add (AVX-512 F has its own, which -mno-fma does not remove):
# it rounds once where the scalar law rounds twice, and the lanes would give other bits
# (src/dem/CMakeLists.txt builds them with -ffp-contract=off). Checked here on any processor.
execute_process(COMMAND objdump -d ${OBJECTS} OUTPUT_VARIABLE code RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "objdump failed on ${OBJECTS}")
endif()
string(REGEX MATCH "vfn?m(add|sub)[0-9a-z]*" fused "${code}")
if(fused)
  message(FATAL_ERROR "an AVX2 or AVX-512 object holds a fused multiply-add: ${fused}")
endif()
message(STATUS "no fused multiply-add")
