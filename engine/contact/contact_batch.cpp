#include "engine/contact/contact_batch.hpp"

#include <cassert>

#include "engine/contact/contact_math.hpp"

namespace aggfit {
namespace {

using simd::Lanes;
using simd::V3;

using simd::lanes;
using simd::store_lane;

}  // namespace

__attribute__((target_clones("avx2", "default"))) void evaluate_contact_batch(
    const ContactBatchContext& c, const ContactLane* list, int count, PairLoad* out,
    ContactGeometry* geometry, double& max_ratio) {
  assert(count >= 1 && count <= 4);
  const Particles& p = *c.particles;
  std::uint32_t q[4], i[4], j[4];
  const HertzMindlin::Constants* law[4];
  for (int l = 0; l < 4; ++l) {  // spare lanes repeat the last contact
    const ContactLane& lane = list[l < count ? l : count - 1];
    q[l] = lane.pair;
    i[l] = lane.i;
    j[l] = lane.j;
    law[l] = &c.laws[p.material[i[l]] * c.materials + p.material[j[l]]].constants();
  }
  const V3<Lanes> dx = simd::load3(p.position, j) - simd::load3(p.position, i);
  const V3<Lanes> dv = simd::load3(p.velocity, j) - simd::load3(p.velocity, i);
  const Lanes r_i = lanes([&](int l) AGGFIT_INLINE { return p.radius[i[l]]; });
  const Lanes r_j = lanes([&](int l) AGGFIT_INLINE { return p.radius[j[l]]; });
  const Lanes m_i = lanes([&](int l) AGGFIT_INLINE { return p.mass[i[l]]; });
  const Lanes m_j = lanes([&](int l) AGGFIT_INLINE { return p.mass[j[l]]; });

  // Kinematics as particle_pair_kinematics builds them.
  contact_math::Kinematics<Lanes> k;
  const Lanes d = simd::root(dot(dx, dx));
  k.n = (1.0 / d) * dx;
  k.overlap = r_i + r_j - d;
  k.arm_i = r_i - 0.5 * k.overlap;
  k.arm_j = r_j - 0.5 * k.overlap;
  k.w_i = simd::load3(p.omega, i);
  k.w_j = simd::load3(p.omega, j);
  k.v_rel = dv - cross(k.arm_j * k.w_j + k.arm_i * k.w_i, k.n);
  k.r_eff = r_i * r_j / (r_i + r_j);
  k.m_eff = m_i * m_j / (m_i + m_j);
  k.inertia_i = k.inertia_j = Lanes{};  // read by the rolling torque only
  if (c.rolling) {
    k.inertia_i = lanes([&](int l) AGGFIT_INLINE { return p.inertia[i[l]]; });
    k.inertia_j = lanes([&](int l) AGGFIT_INLINE { return p.inertia[j[l]]; });
  }

  // One material pair in all four lanes (the common case) needs no gathers.
  contact_math::Law<Lanes> w;
  if (law[0] == law[1] && law[0] == law[2] && law[0] == law[3]) {
    const HertzMindlin::Constants& one = *law[0];
    w = {Lanes{} + one.e_star,   Lanes{} + one.damping_factor, Lanes{} + one.g_star,
         Lanes{} + one.friction, Lanes{} + one.rolling,        Lanes{} + one.damping_ratio};
  } else {
    w = {lanes([&](int l) AGGFIT_INLINE { return law[l]->e_star; }),
         lanes([&](int l) AGGFIT_INLINE { return law[l]->damping_factor; }),
         lanes([&](int l) AGGFIT_INLINE { return law[l]->g_star; }),
         lanes([&](int l) AGGFIT_INLINE { return law[l]->friction; }),
         lanes([&](int l) AGGFIT_INLINE { return law[l]->rolling; }),
         lanes([&](int l) AGGFIT_INLINE { return law[l]->damping_ratio; })};
  }
  V3<Lanes> h = simd::load3(c.history, q);
  const ContactMemory* mem[4] = {&c.memory[q[0]], &c.memory[q[1]], &c.memory[q[2]],
                                 &c.memory[q[3]]};
  contact_math::Memory<Lanes> m{
      simd::load3([&](int l) AGGFIT_INLINE { return &mem[l]->tangential_force.x; }),
      lanes([&](int l) AGGFIT_INLINE { return mem[l]->normal_damping; }),
      lanes([&](int l) AGGFIT_INLINE { return mem[l]->spring_energy; }),
      simd::load3([&](int l) AGGFIT_INLINE { return &mem[l]->rolling_i.x; }),
      simd::load3([&](int l) AGGFIT_INLINE { return &mem[l]->rolling_j.x; })};
  contact_math::Out<Lanes> o;
  contact_math::evaluate(w, k, c.dt, c.rolling, h, m, o);
  const Lanes ratio = k.overlap / k.r_eff;
  for (int l = 0; l < count; ++l) {
    store_lane(&c.history[q[l]].x, h, l);
    ContactMemory& mem_l = c.memory[q[l]];
    store_lane(&mem_l.tangential_force.x, m.tangential_force, l);
    simd::store2(&mem_l.normal_damping, m.normal_damping[l], m.spring_energy[l]);
    store_lane(&mem_l.rolling_i.x, m.rolling_i, l);
    store_lane(&mem_l.rolling_j.x, m.rolling_j, l);
    PairLoad& load = out[l];
    store_lane(&load.force_i.x, o.force_i, l);
    store_lane(&load.torque_i.x, o.torque_i, l);
    store_lane(&load.torque_j.x, o.torque_j, l);
    load.normal_elastic = o.normal_elastic[l];
    simd::store2(&load.damping_loss, o.damping_loss[l], o.friction_loss[l]);
    load.rolling_loss = o.rolling_loss[l];
    if (ratio[l] > max_ratio) max_ratio = ratio[l];
    if (list[l].cohesive) {
      ContactGeometry& g = geometry[l];
      store_lane(&g.n.x, k.n, l);
      g.r_eff = k.r_eff[l];
      g.gap = -k.overlap[l];
    }
  }
}

}  // namespace aggfit
