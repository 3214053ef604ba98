#pragma once
/// Lanes: W contacts computed side by side, one in each element of a vector register -- W = 2
/// with SSE2, which every x86-64 has, W = 4 with AVX2 and W = 8 with AVX-512 (in the
/// translation units built for them, dem/pair_loop_avx2.cpp and dem/pair_loop_avx512.cpp, taken
/// when the processor has it). Each lane performs the IEEE
/// operations of the scalar code in the same order -- a `Real<W>` is a GCC vector of doubles,
/// its arithmetic the element-wise one, its square root the correctly rounded one, a branch
/// becomes a `select` of both results; no fused multiply-add (the AVX2 copy is built with
/// -mno-fma) -- so a lane's result is the scalar result bit for bit
/// (tests/physics/lanes_test.cpp).
#include <cstdint>
#include <type_traits>
#include <utility>

#include <immintrin.h>

#include "core/vec3.hpp"

#define FT4DEM_LANE [[gnu::always_inline]] inline

namespace ft4dem::dem::lanes {

template <int W>
struct Types {
  typedef double Real __attribute__((vector_size(W * sizeof(double))));
  /// A comparison of two Reals: each lane all ones (true) or all zeros.
  typedef std::int64_t Mask __attribute__((vector_size(W * sizeof(double))));
};
template <int W>
using Real = typename Types<W>::Real;
template <int W>
using Mask = typename Types<W>::Mask;

template <int W>
FT4DEM_LANE Real<W> broadcast(double s) {
  return Real<W>{} + s;
}
/// The lanes f(0), ..., f(W - 1).
template <int W, class F>
FT4DEM_LANE Real<W> lanes_of(F&& f) {
  return [&]<int... L>(std::integer_sequence<int, L...>) { return Real<W>{f(L)...}; }(
      std::make_integer_sequence<int, W>{});
}
FT4DEM_LANE Real<2> sqrt(Real<2> a) { return Real<2>(_mm_sqrt_pd(__m128d(a))); }
#ifdef __AVX2__
FT4DEM_LANE Real<4> sqrt(Real<4> a) { return Real<4>(_mm256_sqrt_pd(__m256d(a))); }
#endif
#ifdef __AVX512F__
// The masked form with every lane taken (its pass-through is `a`): GCC 12's _mm512_sqrt_pd
// passes an undefined vector through, which -Wmaybe-uninitialized reports.
FT4DEM_LANE Real<8> sqrt(Real<8> a) {
  return Real<8>(_mm512_mask_sqrt_pd(__m512d(a), __mmask8(0xFF), __m512d(a)));
}
#endif
/// std::fabs: the sign bit cleared.
template <class R>
FT4DEM_LANE R fabs(R a) {
  using M = decltype(a < a);
  return R(M(a) & (M{} + INT64_MAX));
}
/// m ? a : b, lane by lane.
template <class M, class R>
  requires(!std::is_class_v<R>)
FT4DEM_LANE R select(M m, R a, R b) {
  return m ? a : b;
}
/// std::min(a, b): (b < a) ? b : a.
template <class R>
FT4DEM_LANE R min(R a, R b) {
  return select(b < a, b, a);
}
template <class M>
FT4DEM_LANE bool any(M m) {
  std::int64_t r = 0;
  for (int l = 0; l < int(sizeof(M) / sizeof(std::int64_t)); ++l) r |= m[l];
  return r != 0;
}

/// Vec3 of W lanes; every operation is Vec3's, in its order (core/vec3.hpp).
template <int W>
struct V3 {
  using R = Real<W>;
  R x{}, y{}, z{};
  FT4DEM_LANE V3 operator+(const V3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  FT4DEM_LANE V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  FT4DEM_LANE V3 operator-() const { return {-x, -y, -z}; }
  FT4DEM_LANE V3 operator*(R s) const { return {x * s, y * s, z * s}; }
  FT4DEM_LANE V3 operator/(R s) const { return {x / s, y / s, z / s}; }
  FT4DEM_LANE V3& operator+=(const V3& o) {
    x += o.x, y += o.y, z += o.z;
    return *this;
  }
  FT4DEM_LANE V3& operator-=(const V3& o) {
    x -= o.x, y -= o.y, z -= o.z;
    return *this;
  }
  /// Lane l as a Vec3.
  FT4DEM_LANE Vec3 lane(int l) const { return {x[l], y[l], z[l]}; }
  /// Lane l = f(l), a Vec3.
  template <class F>
  FT4DEM_LANE static V3 of(F&& f) {
    return {lanes_of<W>([&](int l) { return f(l).x; }), lanes_of<W>([&](int l) { return f(l).y; }),
            lanes_of<W>([&](int l) { return f(l).z; })};
  }
};

template <int W>
FT4DEM_LANE Real<W> dot(const V3<W>& a, const V3<W>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <int W>
FT4DEM_LANE V3<W> cross(const V3<W>& a, const V3<W>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <int W>
FT4DEM_LANE Real<W> norm2(const V3<W>& a) {
  return dot(a, a);
}
template <int W>
FT4DEM_LANE Real<W> norm(const V3<W>& a) {
  return sqrt(dot(a, a));
}
template <int W>
FT4DEM_LANE V3<W> select(Mask<W> m, const V3<W>& a, const V3<W>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
/// Lane l = items[idx[l]].
template <int W>
FT4DEM_LANE V3<W> gather(const Vec3* items, const int* idx) {
  return V3<W>::of([&](int l) -> const Vec3& { return items[idx[l]]; });
}

}  // namespace ft4dem::dem::lanes
