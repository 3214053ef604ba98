// The pair loop and the walls' law at four lanes (pair_loop.hpp, wall_loop.hpp), built with
// -mavx2 (src/dem/CMakeLists.txt; no -mfma: a fused multiply-add would round differently from
// the scalar law). This file holds nothing else: every function it uses is inlined into
// pair_range_avx2 and wall_range_avx2, so no copy of a shared inline function built for AVX2 can
// stand in for the others' (the build checks this, see src/dem/CMakeLists.txt).
#include "dem/pair_loop.hpp"
#include "dem/wall_loop.hpp"

namespace ft4dem::dem {

template <class Law, bool Uniform, Put P>
void pair_range_avx2(const Law& law, const PairLoop& a, const PairRef* refs, int count,
                     double& worst) {
  pair_range<4, Law, Uniform, P>(law, a, refs, count, worst);
}

template <class Law>
void wall_range_avx2(const Law& law, const PairLoop& a, const WallItem* items, int n,
                     WallResult* out) {
  wall_range<4, Law>(law, a, items, n, out);
}

#define FT4DEM_AVX2_PAIRS(NAME, UNIFORM, PUT)                                                  \
  template void pair_range_avx2<NAME, UNIFORM, PUT>(const NAME&, const PairLoop&,               \
                                                    const PairRef*, int, double&);
#define FT4DEM_AVX2_LAW(NAME, ROLLING, COHESION)                                                \
  using NAME = ContactLaw<NormalHertz, TangentialMindlin, ROLLING, COHESION>;                   \
  FT4DEM_AVX2_PAIRS(NAME, true, Put::in_place)                                                  \
  FT4DEM_AVX2_PAIRS(NAME, true, Put::j_in_place)                                                \
  FT4DEM_AVX2_PAIRS(NAME, false, Put::in_place)                                                 \
  FT4DEM_AVX2_PAIRS(NAME, false, Put::j_in_place)                                               \
  template void wall_range_avx2<NAME>(const NAME&, const PairLoop&, const WallItem*, int,        \
                                      WallResult*);
FT4DEM_AVX2_LAW(LawNoneNone, RollingNone, CohesionNone)
FT4DEM_AVX2_LAW(LawNoneSjkr2, RollingNone, CohesionSjkr2)
FT4DEM_AVX2_LAW(LawCdtNone, RollingCdt, CohesionNone)
FT4DEM_AVX2_LAW(LawCdtSjkr2, RollingCdt, CohesionSjkr2)
#undef FT4DEM_AVX2_LAW
#undef FT4DEM_AVX2_PAIRS

}  // namespace ft4dem::dem
