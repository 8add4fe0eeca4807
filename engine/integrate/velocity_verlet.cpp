#include "engine/integrate/velocity_verlet.hpp"

namespace aggfit {

void VelocityVerlet::first_half(Particles& p, double dt, int threads) const {
  const double half = 0.5 * dt;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!p.fixed[a]) {
      p.velocity[a] += (half / p.mass[a]) * p.force[a];
      p.omega[a] += (half / p.inertia[a]) * p.torque[a];
    }
    p.position[a] += dt * p.velocity[a];
  }
}

void VelocityVerlet::damp(Particles& p, int threads) const {
  const double c = damping_.global;
  if (!(c > 0.0)) return;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t a = 0; a < p.size(); ++a) {
    p.force[a] -= (c * p.mass[a]) * p.velocity[a];  // booked in second_half
    p.torque[a] -= (c * p.inertia[a]) * p.omega[a];
  }
}

void VelocityVerlet::second_half(Particles& p, double dt, int threads) {
  // The drag -c m v(t + dt/2) acts half before and half after t + dt, so its share of the
  // budget is c m v(t + dt/2) . v(t + dt) dt.
  const double half = 0.5 * dt;
  const double drag = damping_.global;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.fixed[a]) continue;
    const Vec3 v_half = p.velocity[a], w_half = p.omega[a];
    p.velocity[a] += (half / p.mass[a]) * p.force[a];
    p.omega[a] += (half / p.inertia[a]) * p.torque[a];
    if (drag > 0.0) {
      drag_loss_[a] +=
          drag * (p.mass[a] * dot(v_half, p.velocity[a]) + p.inertia[a] * dot(w_half, p.omega[a])) *
          dt;
    }
  }
}

void VelocityVerlet::permute(const std::vector<std::size_t>& order) {
  std::vector<double> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = drag_loss_[order[k]];
  drag_loss_.swap(out);
}

double VelocityVerlet::global_dissipation(const std::vector<std::size_t>& id_order) const {
  double e = 0.0;
  for (const std::size_t a : id_order) e += drag_loss_[a];
  return e;
}

}  // namespace aggfit
