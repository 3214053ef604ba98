// The pair loop at eight lanes (pair_loop.hpp), built with -mavx512f (src/dem/CMakeLists.txt;
// -ffp-contract=off: a fused multiply-add would round differently from the scalar law).
// As pair_loop_avx2.cpp: it holds nothing else, and every function it uses is inlined into
// pair_range_avx512 (the build checks this). The walls' law stays at four lanes.
#include "dem/pair_loop.hpp"

namespace ft4dem::dem {

template <class Law, bool Uniform, Put P, Walk L>
void pair_range_avx512(const Law& law, const PairLoop& a, const PairRef* refs, int count,
                       double& worst, NearOut* near) {
  pair_range<8, Law, Uniform, P, L>(law, a, refs, count, worst, near);
}

#define FT4DEM_ISA_PAIRS pair_range_avx512
#include "dem/pair_loop_instances.inc"
#undef FT4DEM_ISA_PAIRS

}  // namespace ft4dem::dem
