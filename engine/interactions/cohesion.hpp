// The cohesion slot (MODEL.md §4–5): the attraction between particles and between a particle
// and a wall, for touching, separated and bonded pairs alike (a solid bridge does not screen the
// attraction of the surfaces beside it, decision 8). The force pass asks it two things: how far
// does it reach, and how strong is it at a given gap; the direction (along the pair normal,
// towards the partner) is geometry and stays in the pass.
//
// The law is one of the registered cohesion laws (`CohesionLaw`). A law L is a small const
// evaluator with
//   bool active() const;                            // false: the law exerts nothing
//   double range() const;                           // surface gap at and beyond which F = 0, m
//   double force(double r_eff, double gap) const;   // attractive magnitude, N (gap < 0: overlap)
//   double energy(double r_eff, double gap) const;  // its potential, 0 at and beyond range(), J
// Walls use the same law with R* = R_i (a plane is a sphere of infinite radius) and their own
// strength. Adding a law: one header with L, its entry in `CohesionLaw` below and its config
// binding (ARCHITECTURE.md, "Adding a cohesion law"); nothing in the force pass changes.
#pragma once

#include <variant>

#include "engine/contact/van_der_waals.hpp"

namespace aggfit {

// Every cohesion law the engine can run. The first is the default.
using CohesionLaw = std::variant<VanDerWaals>;

class Cohesion {
 public:
  Cohesion() : Cohesion(VanDerWaals{0.0}, VanDerWaals{0.0}) {}
  // `pair`: between particles; `wall`: between a particle and a plane wall.
  Cohesion(CohesionLaw pair, CohesionLaw wall)
      : pair_(pair),
        wall_(wall),
        pair_on_(std::visit([](const auto& l) { return l.active(); }, pair_)),
        wall_on_(std::visit([](const auto& l) { return l.active(); }, wall_)),
        pair_range_(std::visit([](const auto& l) { return l.range(); }, pair_)),
        wall_range_(std::visit([](const auto& l) { return l.range(); }, wall_)) {}

  // Whether particle–particle cohesion is on (MODEL.md §5: then between every pair within
  // pair_range(), bonded or not, so a bond's breakage changes nothing in it).
  bool on() const { return pair_on_; }
  // Whether particle–wall cohesion is on at all.
  bool acts_on_walls() const { return wall_on_; }
  // Surface gaps below which a pair (a particle–wall pair) attracts, m; 0 when off.
  double pair_range() const { return pair_on_ ? pair_range_ : 0.0; }
  double wall_range() const { return wall_on_ ? wall_range_ : 0.0; }

  // Attractive magnitude and potential of a particle pair at surface gap `gap`.
  double pair_force(double r_eff, double gap) const {
    return std::visit([&](const auto& l) { return l.force(r_eff, gap); }, pair_);
  }
  double pair_energy(double r_eff, double gap) const {
    return std::visit([&](const auto& l) { return l.energy(r_eff, gap); }, pair_);
  }
  // The same for a particle of radius r at gap `gap` from a wall (R* = r).
  double wall_force(double r, double gap) const {
    return std::visit([&](const auto& l) { return l.force(r, gap); }, wall_);
  }
  double wall_energy(double r, double gap) const {
    return std::visit([&](const auto& l) { return l.energy(r, gap); }, wall_);
  }

 private:
  CohesionLaw pair_, wall_;
  bool pair_on_, wall_on_;
  double pair_range_, wall_range_;
};

}  // namespace aggfit
