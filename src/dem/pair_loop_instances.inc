// The instances of one ISA's pair loop, FT4DEM_ISA_PAIRS<Law, Uniform, Put, Walk> (a function
// template of pair_loop.hpp's signature), for every law with a lane form, both beds and every
// walk the engine takes: included by the translation unit built for that ISA
// (pair_loop_avx2.cpp, pair_loop_avx512.cpp), inside namespace ft4dem::dem.
#define FT4DEM_ISA_PAIR(NAME, UNIFORM, PUT, WALK)                                              \
  template void FT4DEM_ISA_PAIRS<NAME, UNIFORM, PUT, WALK>(const NAME&, const PairLoop&,        \
                                                           const PairRef*, int, double&,        \
                                                           NearOut*);
#define FT4DEM_ISA_WALKS(NAME, UNIFORM)                                                        \
  FT4DEM_ISA_PAIR(NAME, UNIFORM, Put::in_place, Walk::list)                                     \
  FT4DEM_ISA_PAIR(NAME, UNIFORM, Put::in_place, Walk::renew)                                    \
  FT4DEM_ISA_PAIR(NAME, UNIFORM, Put::in_place, Walk::pairs)                                    \
  FT4DEM_ISA_PAIR(NAME, UNIFORM, Put::in_place, Walk::pairs_renew)                              \
  FT4DEM_ISA_PAIR(NAME, UNIFORM, Put::j_in_place, Walk::list)                                   \
  FT4DEM_ISA_PAIR(NAME, UNIFORM, Put::j_in_place, Walk::renew)
#define FT4DEM_ISA_LAW(NAME, ROLLING, COHESION)                                                 \
  using NAME = ContactLaw<NormalHertz, TangentialMindlin, ROLLING, COHESION>;                   \
  FT4DEM_ISA_WALKS(NAME, true)                                                                  \
  FT4DEM_ISA_WALKS(NAME, false)
FT4DEM_ISA_LAW(LawNoneNone, RollingNone, CohesionNone)
FT4DEM_ISA_LAW(LawNoneSjkr2, RollingNone, CohesionSjkr2)
FT4DEM_ISA_LAW(LawCdtNone, RollingCdt, CohesionNone)
FT4DEM_ISA_LAW(LawCdtSjkr2, RollingCdt, CohesionSjkr2)
#undef FT4DEM_ISA_LAW
#undef FT4DEM_ISA_WALKS
#undef FT4DEM_ISA_PAIR
