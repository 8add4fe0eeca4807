// Analysis of one force–displacement test (MODEL.md §10, paper Eq. 1): deformation energies by
// trapezoids and breakage detection on the loading branch. Used for simulated and measured
// curves alike.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aggfit {

// One branch: displacement h (m) and force F (N), in the order recorded.
struct Branch {
  std::vector<double> h, f;
  std::size_t size() const { return h.size(); }
};

// Trapezoidal work of f along h, whatever the direction of h: |sum dh (f_k + f_k+1)/2|
// (signed, so that noise in a measured h cancels rather than adding up).
double integrate(const Branch& b);

struct CurveEnergies {
  double total = 0;    // E_tot = int_0^hmax F_load dh, J
  double elastic = 0;  // E_el = int_0^hmax F_unload dh (F_unload >= 0), J
  double plastic = 0;  // E_pl = E_tot - E_el, J
  // E_pl / E_el; +inf when E_el = 0.
  double plastic_over_elastic() const;
};

// The same of max(f, 0), a segment through zero counted to its linearly interpolated crossing.
double integrate_positive(const Branch& b);

// Eq. 1 on a loading branch (h rising from 0 to hmax) and an unloading branch (from hmax
// down); unloading forces below zero count as zero (the punch has lost contact, or vdW pulls
// it: the pull-off is not elastic recovery), the crossing interpolated (integrate_positive).
CurveEnergies curve_energies(const Branch& loading, const Branch& unloading);

struct Breakage {
  bool found = false;
  double force = 0;         // the largest loading force before the first drop, N
  double displacement = 0;  // h at that force, m
  std::size_t index = 0;    // sample index of that force in the branch
};

// The first drop of the loading force by at least drop_fraction below its running maximum
// (MODEL.md §10); the breakage force is the running maximum at that moment. With `broken` (a
// simulated curve: bonds broken so far at each point of the branch) a drop counts only if bonds
// broke during it, since the running maximum (a drop with every bond intact is rearrangement);
// without (a measured curve) every drop counts.
Breakage detect_breakage(const Branch& loading, double drop_fraction,
                         const std::vector<std::int64_t>& broken = {});

}  // namespace aggfit
