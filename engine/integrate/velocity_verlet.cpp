#include "engine/integrate/velocity_verlet.hpp"

#include <cmath>
#include <type_traits>

#include "engine/core/parallel.hpp"

namespace aggfit {

void VelocityVerlet::first_half(Particles& p, double dt, int threads) const {
  const double half = 0.5 * dt;
  parallel_for(p.size(), threads, [&](std::size_t a) {
    if (!p.fixed[a]) {
      p.velocity[a] += (half / p.mass[a]) * p.force[a];
      p.omega[a] += (half / p.inertia[a]) * p.torque[a];
    }
    p.position[a] += dt * p.velocity[a];
  });
}

namespace {

// -alpha |u| sign(v) per component: zero where the particle does not move along it.
Vec3 local_term(double alpha, const Vec3& u, const Vec3& v) {
  auto c = [alpha](double uk, double vk) {
    return vk > 0.0 ? -alpha * std::fabs(uk) : vk < 0.0 ? alpha * std::fabs(uk) : 0.0;
  };
  return {c(u.x, v.x), c(u.y, v.y), c(u.z, v.z)};
}

double sum_in(const std::vector<double>& tally, const std::vector<std::size_t>& order) {
  double e = 0.0;
  for (const std::size_t a : order) e += tally[a];
  return e;
}

}  // namespace

void VelocityVerlet::resize(std::size_t n) {
  drag_loss_.resize(n);
  local_loss_.resize(n);
  local_force_.resize(n);
  local_torque_.resize(n);
}

void VelocityVerlet::damp(Particles& p, int threads) {
  const double c = damping_.global, alpha = damping_.local;
  if (!(c > 0.0) && !(alpha > 0.0)) return;
  parallel_for(p.size(), threads, [&](std::size_t a) {
    if (alpha > 0.0) {  // from the unbalanced loads, before the drag joins them
      local_force_[a] = local_term(alpha, p.force[a], p.velocity[a]);
      local_torque_[a] = local_term(alpha, p.torque[a], p.omega[a]);
      p.force[a] += local_force_[a];  // booked in second_half
      p.torque[a] += local_torque_[a];
    }
    if (c > 0.0) {
      p.force[a] -= (c * p.mass[a]) * p.velocity[a];
      p.torque[a] -= (c * p.inertia[a]) * p.omega[a];
    }
  });
}

void VelocityVerlet::second_half(Particles& p, double dt, int threads) {
  // A damping force F_d evaluated with v(t + dt/2) acts half before and half after t + dt, so
  // its share of the budget is -F_d . v(t + dt) dt (the mean of the two half-step velocities):
  // c m v(t + dt/2) . v(t + dt) dt for the drag.
  const double half = 0.5 * dt;
  const double drag = damping_.global, alpha = damping_.local;
  parallel_for(p.size(), threads, [&](std::size_t a) {
    if (p.fixed[a]) return;
    const Vec3 v_half = p.velocity[a], w_half = p.omega[a];
    p.velocity[a] += (half / p.mass[a]) * p.force[a];
    p.omega[a] += (half / p.inertia[a]) * p.torque[a];
    if (drag > 0.0) {
      drag_loss_[a] +=
          drag * (p.mass[a] * dot(v_half, p.velocity[a]) + p.inertia[a] * dot(w_half, p.omega[a])) *
          dt;
    }
    if (alpha > 0.0)
      local_loss_[a] -=
          (dot(local_force_[a], p.velocity[a]) + dot(local_torque_[a], p.omega[a])) * dt;
  });
}

void VelocityVerlet::permute(const std::vector<std::size_t>& order) {
  auto apply = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
    v.swap(out);
  };
  apply(drag_loss_);
  apply(local_loss_);
}

double VelocityVerlet::global_dissipation(const std::vector<std::size_t>& id_order) const {
  return sum_in(drag_loss_, id_order);
}

double VelocityVerlet::local_dissipation(const std::vector<std::size_t>& id_order) const {
  return sum_in(local_loss_, id_order);
}

}  // namespace aggfit
