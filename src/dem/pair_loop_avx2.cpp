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

#define FT4DEM_AVX2_PAIRS(NAME, UNIFORM, PUT, WALK)                                            \
  template void pair_range_avx2<NAME, UNIFORM, PUT, WALK>(const NAME&, const PairLoop&,         \
                                                          const PairRef*, int, double&,         \
                                                          NearOut*);
#define FT4DEM_AVX2_WALKS(NAME, UNIFORM)                                                       \
  FT4DEM_AVX2_PAIRS(NAME, UNIFORM, Put::in_place, Walk::list)                                   \
  FT4DEM_AVX2_PAIRS(NAME, UNIFORM, Put::in_place, Walk::renew)                                  \
  FT4DEM_AVX2_PAIRS(NAME, UNIFORM, Put::in_place, Walk::pairs)                                  \
  FT4DEM_AVX2_PAIRS(NAME, UNIFORM, Put::in_place, Walk::pairs_renew)                            \
  FT4DEM_AVX2_PAIRS(NAME, UNIFORM, Put::j_in_place, Walk::list)                                 \
  FT4DEM_AVX2_PAIRS(NAME, UNIFORM, Put::j_in_place, Walk::renew)
#define FT4DEM_AVX2_LAW(NAME, ROLLING, COHESION)                                                \
  using NAME = ContactLaw<NormalHertz, TangentialMindlin, ROLLING, COHESION>;                   \
  FT4DEM_AVX2_WALKS(NAME, true)                                                                 \
  FT4DEM_AVX2_WALKS(NAME, false)                                                                \
  template void wall_range_avx2<NAME>(const NAME&, const PairLoop&, const WallItem*, int,        \
                                      WallResult*);
FT4DEM_AVX2_LAW(LawNoneNone, RollingNone, CohesionNone)
FT4DEM_AVX2_LAW(LawNoneSjkr2, RollingNone, CohesionSjkr2)
FT4DEM_AVX2_LAW(LawCdtNone, RollingCdt, CohesionNone)
FT4DEM_AVX2_LAW(LawCdtSjkr2, RollingCdt, CohesionSjkr2)
#undef FT4DEM_AVX2_LAW
#undef FT4DEM_AVX2_WALKS
#undef FT4DEM_AVX2_PAIRS

}  // namespace ft4dem::dem
