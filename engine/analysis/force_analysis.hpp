// Force analyses of an indentation snapshot (MODEL.md §10; paper Figs. 6–9): per-particle force
// sums and Love–Weber stresses, the layer force distribution below the punch (Fig. 8) and the
// hoop-direction ("radial", Eq. 17–18) contact forces averaged over the height (Fig. 9).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/system/system.hpp"

namespace aggfit {

// The state at one moment, in particle-ID order.
struct Snapshot {
  std::string label;  // "h=0.50", "max", "end"
  double h = 0;       // punch displacement, m
  double time = 0;    // s
  Vec3 axis;          // the load axis passes through (axis.x, axis.y), vertical
  std::vector<std::int64_t> id;
  std::vector<Vec3> position, velocity;  // m, m/s
  std::vector<double> radius;            // m
  std::vector<double> force_sum;         // sum of |f| over the particle's interactions, N
  // Love–Weber stress sigma = (1/V) sum_c f_c (x) l_c (tension > 0), row-major 3x3 per
  // particle, and its cylindrical components about the load axis, Pa.
  std::vector<double> stress;  // 9 N
  std::vector<double> stress_radial, stress_hoop, stress_axial;
  // Intact and broken bonds: the particles' indices in this snapshot, state, normal force.
  std::vector<std::int64_t> bond_a, bond_b, bond_intact;
  std::vector<double> bond_normal_force;       // N, tension > 0 (0 when broken)
  std::vector<InteractionForce> interactions;  // not written; for the analyses below
};

Snapshot take_snapshot(const System& s, const std::string& label, double h, const Vec3& axis);

// Fig. 8: slices at depth k x spacing x aggregate radius below the punch face (k = 1..layers);
// the particles cut by a slice, their distance from the load axis and force sum / reference.
struct LayerProfile {
  double depth = 0;  // m below the punch face
  std::vector<double> radius, force;
};
std::vector<LayerProfile> layer_forces(const Snapshot& s, double punch_z, double aggregate_radius,
                                       double spacing, int layers, double reference_force);

// Eq. 17–18: for every particle–particle interaction, alpha = atan2 of its in-plane position,
// beta = atan2 of its in-plane force, |F_t| = |F_xy| |cos(beta - alpha - 90 deg)|: the force
// across meridian planes that opens radial cracks. Averaged over the whole height in rings of
// width `bin` about the load axis.
struct RadialProfile {
  std::vector<double> radius, mean_force;
  std::vector<std::int64_t> count;
};
RadialProfile radial_forces(const Snapshot& s, double bin);

}  // namespace aggfit
