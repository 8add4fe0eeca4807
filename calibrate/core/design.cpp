#include "calibrate/core/design.hpp"

#include <algorithm>
#include <cassert>
#include <numeric>

#include "engine/core/random.hpp"

namespace aggfit {

Design latin_hypercube(int n, int dims, std::uint64_t seed) {
  Random rng(seed);
  Design d(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(dims)));
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int j = 0; j < dims; ++j) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) {  // Fisher-Yates with our own generator: portable
      const int k = static_cast<int>(rng.uniform() * (i + 1));
      std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(std::min(k, i))]);
    }
    for (int i = 0; i < n; ++i)
      d[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          (perm[static_cast<std::size_t>(i)] + rng.uniform()) / n;
  }
  return d;
}

namespace {

// Joe & Kuo (2008), new-joe-kuo-6.21201, dimensions 2..12: degree s, coefficients a, m_1..m_s.
struct Direction {
  int s, a;
  int m[6];
};
constexpr Direction kDirections[kSobolMaxDims - 1] = {
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
};

constexpr int kBits = 52;

std::vector<std::uint64_t> direction_numbers(int dim) {
  std::vector<std::uint64_t> v(kBits + 1);
  if (dim == 0) {
    for (int i = 1; i <= kBits; ++i)
      v[static_cast<std::size_t>(i)] = std::uint64_t{1} << (kBits - i);
    return v;
  }
  const Direction& d = kDirections[dim - 1];
  for (int i = 1; i <= std::min(d.s, kBits); ++i)
    v[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(d.m[i - 1]) << (kBits - i);
  for (int i = d.s + 1; i <= kBits; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    v[ui] = v[ui - static_cast<std::size_t>(d.s)] ^ (v[ui - static_cast<std::size_t>(d.s)] >> d.s);
    for (int k = 1; k < d.s; ++k)
      v[ui] ^= ((static_cast<std::uint64_t>(d.a) >> (d.s - 1 - k)) & 1u) *
               v[ui - static_cast<std::size_t>(k)];
  }
  return v;
}

}  // namespace

Design sobol(int n, int dims, int skip) {
  assert(dims >= 1 && dims <= kSobolMaxDims);
  std::vector<std::vector<std::uint64_t>> v;
  for (int j = 0; j < dims; ++j) v.push_back(direction_numbers(j));
  std::vector<std::uint64_t> x(static_cast<std::size_t>(dims), 0);
  Design out;
  const double scale = 1.0 / static_cast<double>(std::uint64_t{1} << kBits);
  for (int i = 0; i < skip + n; ++i) {
    if (i >= skip) {
      std::vector<double> p;
      for (int j = 0; j < dims; ++j)
        p.push_back(static_cast<double>(x[static_cast<std::size_t>(j)]) * scale);
      out.push_back(p);
    }
    // Gray code: flip the direction number of the lowest zero bit of i.
    int c = 1;
    for (unsigned value = static_cast<unsigned>(i); value & 1u; value >>= 1) ++c;
    for (int j = 0; j < dims; ++j)
      x[static_cast<std::size_t>(j)] ^= v[static_cast<std::size_t>(j)][static_cast<std::size_t>(c)];
  }
  return out;
}

}  // namespace aggfit
