// The Hertz–Mindlin spring laws (MODEL.md §2, paper Eq. 2–5), written once for every caller:
// the contact step (contact_math.hpp, on doubles and on 4 lanes) and the energy and analysis
// computes (HertzNormal, MindlinTangential). `root` is sqrt(R* delta), which the step shares
// between the normal and tangential springs. Plain arithmetic only, so this header includes
// nothing and instantiates for any number type with * and + (always inline: the 4-lane type
// must not cross a call between the AVX2 kernel clone and default code).
#pragma once

namespace aggfit::hertz {

// Normal spring force F_n^c = 4/3 E* sqrt(R*) delta^(3/2), N.
template <class T, class E>
[[gnu::always_inline]] inline T normal_force(const E& e_star, const T& root, const T& delta) {
  return (4.0 / 3.0) * e_star * root * delta;
}
// Normal stiffness S_n = dF/d delta = 2 E* sqrt(R* delta), N/m.
template <class T, class E>
[[gnu::always_inline]] inline T normal_stiffness(const E& e_star, const T& root) {
  return 2.0 * e_star * root;
}
// Normal potential U = 8/15 E* sqrt(R*) delta^(5/2), J.
template <class T, class E>
[[gnu::always_inline]] inline T normal_energy(const E& e_star, const T& root, const T& delta) {
  return 8.0 / 15.0 * e_star * root * delta * delta;
}
// Mindlin tangential stiffness S_t = 8 G* sqrt(R* delta), N/m.
template <class T, class G>
[[gnu::always_inline]] inline T tangential_stiffness(const G& g_star, const T& root) {
  return 8.0 * g_star * root;
}

}  // namespace aggfit::hertz
