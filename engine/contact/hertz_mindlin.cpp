#include "engine/contact/hertz_mindlin.hpp"

#include <cassert>
#include <numbers>

#include "engine/contact/contact_math.hpp"

namespace aggfit {
namespace {

using contact_math::V3;

V3<double> in(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 out(const V3<double>& v) { return {v.x, v.y, v.z}; }

}  // namespace

double damping_ratio_from_restitution(double restitution) {
  assert(restitution > 0.0 && restitution <= 1.0);
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

PairLoad HertzMindlin::evaluate(const PairKinematics& k, Vec3& history,
                                ContactMemory& memory) const {
  const Constants& c = constants_;
  const contact_math::Law<double> law{c.e_star,   c.damping_factor, c.g_star,
                                      c.friction, c.rolling,        c.damping_ratio};
  const contact_math::Kinematics<double> kin{in(k.n),     k.overlap,     k.arm_i,       k.arm_j,
                                             in(k.v_rel), in(k.omega_i), in(k.omega_j), k.r_eff,
                                             k.m_eff,     k.inertia_i,   k.inertia_j};
  contact_math::Memory<double> m{in(memory.tangential_force), memory.normal_damping,
                                 memory.spring_energy, in(memory.rolling_i), in(memory.rolling_j)};
  V3<double> h = in(history);
  contact_math::Out<double> o;
  contact_math::evaluate(law, kin, k.dt, c.rolling > 0.0, h, m, o);
  history = out(h);
  memory = {out(m.tangential_force), m.normal_damping, m.spring_energy, out(m.rolling_i),
            out(m.rolling_j)};
  PairLoad load{out(o.force_i), out(o.torque_i), out(o.torque_j)};
  load.normal_elastic = o.normal_elastic;
  load.damping_loss = o.damping_loss;
  load.friction_loss = o.friction_loss;
  load.rolling_loss = o.rolling_loss;
  return load;
}

}  // namespace aggfit
