// The one integrator (MODEL.md §6): velocity Verlet as kick–drift, forces, kick, with a place
// for damping terms between the force pass and the second kick. A damping term adds its force
// and torque to each particle's sums after every interaction (so it is the last term of the
// fixed summation order) and books the energy it takes in the second kick, where its
// trapezoid-consistent share is known. Two terms, both opt-in and each with its own ledger
// entry: the global drag -c m v, -c I w, and local (Cundall) damping, per degree of freedom
// -alpha |F| sign(v) and -alpha |T| sign(w) with F, T the particle's unbalanced force and torque
// (MODEL.md §6a; PFC, YADE): it takes energy only where the net force is unbalanced.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/particles/particles.hpp"

namespace aggfit {

class VelocityVerlet {
 public:
  struct Damping {
    double global = 0.0;  // c, 1/s, >= 0: drag -c m v and -c I w (0 = off)
    double local = 0.0;   // alpha in [0, 1): local damping (0 = off)
  };

  VelocityVerlet() = default;
  explicit VelocityVerlet(Damping damping) : damping_(damping) {}

  // First half: v += F/m dt/2, w += T/I dt/2 (fixed particles keep their velocity), x += v dt.
  void first_half(Particles& p, double dt, int threads) const;
  // Adds the damping terms to the forces and torques of the pass (the unbalanced loads).
  void damp(Particles& p, int threads);
  // Second half kick, booking what the damping terms took over the step.
  void second_half(Particles& p, double dt, int threads);

  // Per-particle tallies (storage order, permuted with the particles); System::initialize sizes
  // them.
  void resize(std::size_t n);
  void permute(const std::vector<std::size_t>& order);
  // Energy the global drag (the local damping) dissipated since the start, summed in the given
  // (ID) order, J.
  double global_dissipation(const std::vector<std::size_t>& id_order) const;
  double local_dissipation(const std::vector<std::size_t>& id_order) const;

  void set_damping(const Damping& d) { damping_ = d; }

 private:
  Damping damping_;
  std::vector<double> drag_loss_, local_loss_;
  // Scratch: the local damping force and torque of the step (read by the second kick).
  std::vector<Vec3> local_force_, local_torque_;
};

}  // namespace aggfit
