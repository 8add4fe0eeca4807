// Four doubles as one GCC vector, and the little algebra the batched kernels (bonds, contacts)
// are written in once for `double` and for `Lanes`: every lane then does exactly the operations
// the scalar code does, in the same order, so a batch gives bitwise the scalar results. Include
// it only in kernels: the 32-byte type needs -Wno-psabi, and everything here is always_inline so
// that lanes never cross a call between an AVX2 clone and default-target code (their ABIs
// differ).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace aggfit::simd {

typedef double Lanes __attribute__((vector_size(32)));       // four doubles
typedef std::int64_t Mask __attribute__((vector_size(32)));  // a comparison of two Lanes

template <class T>
struct V3 {
  T x, y, z;
};

template <class T>
[[gnu::always_inline]] inline V3<T> operator+(const V3<T>& a, const V3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator-(const V3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator*(const T& s, const V3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
[[gnu::always_inline]] inline T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
[[gnu::always_inline]] inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

[[gnu::always_inline]] inline double root(double x) { return std::sqrt(x); }
[[gnu::always_inline]] inline Lanes root(Lanes x) {
  Lanes r;
  for (int l = 0; l < 4; ++l) r[l] = std::sqrt(x[l]);
  return r;
}

// Branch-free choice: `m ? a : b` per lane. Comparisons of doubles give bool, of Lanes a Mask.
[[gnu::always_inline]] inline double select(bool m, double a, double b) { return m ? a : b; }
[[gnu::always_inline]] inline Lanes select(Mask m, Lanes a, Lanes b) { return m ? a : b; }
template <class M, class T>
[[gnu::always_inline]] inline V3<T> select(const M& m, const V3<T>& a, const V3<T>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
[[gnu::always_inline]] inline bool both(bool a, bool b) { return a && b; }
[[gnu::always_inline]] inline Mask both(Mask a, Mask b) { return a & b; }
[[gnu::always_inline]] inline double min(double a, double b) { return a < b ? a : b; }
[[gnu::always_inline]] inline Lanes min(Lanes a, Lanes b) { return a < b ? a : b; }
[[gnu::always_inline]] inline double abs(double a) { return a < 0.0 ? -a : a; }
[[gnu::always_inline]] inline Lanes abs(Lanes a) { return a < 0.0 ? -a : a; }

// Stores lane l of (x, y, z) at dst[0..2] as one 16-byte store of (x, y) and one of z. The code
// that reads the results back soon after (the force sums) loads (x, y) as one 16-byte pair;
// three 8-byte stores would defeat the CPU's store-to-load forwarding and stall each such load
// (measured: 17 % of the bond kernel's time was one such stall).
typedef double Pair __attribute__((vector_size(16)));
[[gnu::always_inline]] inline void store3(double* dst, double x, double y, double z) {
  const Pair xy{x, y};
  std::memcpy(dst, &xy, sizeof xy);
  dst[2] = z;
}
[[gnu::always_inline]] inline void store2(double* dst, double x, double y) {
  const Pair xy{x, y};
  std::memcpy(dst, &xy, sizeof xy);
}

// Gathers and scatters of the kernels: lanes from four scalars (the compiler assembles them in
// registers), vectors from four stored Vec3s (load3), and lane l back out. Everything that takes or
// returns lanes by value, lambdas included (AGGFIT_INLINE), is always_inline: a kernel's AVX2 clone
// and default-target helpers would disagree on how a 32-byte vector is returned (GCC's -Wpsabi
// note), which breaks unoptimized builds (the asan preset).
#define AGGFIT_INLINE __attribute__((always_inline))
template <typename F>
[[gnu::always_inline]] inline Lanes lanes(F&& f) {
  return Lanes{f(0), f(1), f(2), f(3)};
}
// Four stored vectors (x, y, z contiguous at each pointer) as lanes: (x, y) pairs loaded 16
// bytes at a time and transposed, z gathered: fewer instructions than four scalars per axis.
[[gnu::always_inline]] inline V3<Lanes> load3(const double* a, const double* b, const double* c,
                                              const double* d) {
  Pair pa, pb, pc, pd;
  std::memcpy(&pa, a, sizeof pa);
  std::memcpy(&pb, b, sizeof pb);
  std::memcpy(&pc, c, sizeof pc);
  std::memcpy(&pd, d, sizeof pd);
  const Lanes ab = __builtin_shufflevector(pa, pb, 0, 1, 2, 3);  // ax ay bx by
  const Lanes cd = __builtin_shufflevector(pc, pd, 0, 1, 2, 3);  // cx cy dx dy
  return {__builtin_shufflevector(ab, cd, 0, 2, 4, 6), __builtin_shufflevector(ab, cd, 1, 3, 5, 7),
          Lanes{a[2], b[2], c[2], d[2]}};
}
template <typename F>  // f(l) -> pointer to the x of lane l's vector
[[gnu::always_inline]] inline V3<Lanes> load3(F&& f) {
  return load3(f(0), f(1), f(2), f(3));
}
// Elements index[0..3] of an array of vectors (a std::vector<Vec3> of particle data, a Vec3*).
template <class Vectors>
[[gnu::always_inline]] inline V3<Lanes> load3(const Vectors& v, const std::uint32_t* index) {
  return load3(&v[index[0]].x, &v[index[1]].x, &v[index[2]].x, &v[index[3]].x);
}
[[gnu::always_inline]] inline void store_lane(double* dst, const V3<Lanes>& v, int l) {
  store3(dst, v.x[l], v.y[l], v.z[l]);
}

}  // namespace aggfit::simd
