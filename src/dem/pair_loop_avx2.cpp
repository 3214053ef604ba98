// The pair loop and the walls' law at four lanes (pair_loop.hpp, wall_loop.hpp), built with
// -mavx2 (src/dem/CMakeLists.txt; no -mfma: a fused multiply-add would round differently from
// the scalar law). This file holds nothing else: every function it uses is inlined into
// pair_range_avx2 and wall_range_avx2, so no copy of a shared inline function built for AVX2 can
// stand in for the others' (the build checks this, see src/dem/CMakeLists.txt).
#include "dem/pair_loop.hpp"
#include "dem/wall_loop.hpp"

namespace ft4dem::dem {

template <class Law, bool Uniform, Put P, Walk L>
void pair_range_avx2(const Law& law, const PairLoop& a, const PairRef* refs, int count,
                     double& worst, NearOut* near) {
  pair_range<4, Law, Uniform, P, L>(law, a, refs, count, worst, near);
}

template <class Law>
void wall_range_avx2(const Law& law, const PairLoop& a, const WallItem* items, int n,
                     WallResult* out) {
  wall_range<4, Law>(law, a, items, n, out);
}

#define FT4DEM_ISA_PAIRS pair_range_avx2
#include "dem/pair_loop_instances.inc"
#undef FT4DEM_ISA_PAIRS

#define FT4DEM_AVX2_WALLS(ROLLING, COHESION)                                                    \
  template void wall_range_avx2<ContactLaw<NormalHertz, TangentialMindlin, ROLLING, COHESION>>( \
      const ContactLaw<NormalHertz, TangentialMindlin, ROLLING, COHESION>&, const PairLoop&,     \
      const WallItem*, int, WallResult*);
FT4DEM_AVX2_WALLS(RollingNone, CohesionNone)
FT4DEM_AVX2_WALLS(RollingNone, CohesionSjkr2)
FT4DEM_AVX2_WALLS(RollingCdt, CohesionNone)
FT4DEM_AVX2_WALLS(RollingCdt, CohesionSjkr2)
#undef FT4DEM_AVX2_WALLS

}  // namespace ft4dem::dem
