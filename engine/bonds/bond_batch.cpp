#include "engine/bonds/bond_batch.hpp"

#include <cassert>

#include "engine/bonds/bond_math.hpp"

namespace aggfit {
namespace {

using bond_math::Lanes;
using bond_math::V3;

using simd::lanes;
using simd::store_lane;

[[gnu::always_inline]] inline Vec3 get(const V3<Lanes>& v, int l) {
  return {v.x[l], v.y[l], v.z[l]};
}

}  // namespace

__attribute__((target_clones("avx2", "default"))) void evaluate_bond_batch(
    const SolidBond& law, const Particles& p, BondTable& table, const std::uint32_t* list,
    int count, double dt, BondResult* out) {
  assert(count >= 1 && count <= 4);
  std::uint32_t bond[4], i[4], j[4];
  for (int l = 0; l < 4; ++l) {  // spare lanes repeat the last bond
    bond[l] = list[l < count ? l : count - 1];
    i[l] = table.index_i[bond[l]];
    j[l] = table.index_j[bond[l]];
  }
  const V3<Lanes> dx = simd::load3(p.position, j) - simd::load3(p.position, i);
  const V3<Lanes> dv = simd::load3(p.velocity, j) - simd::load3(p.velocity, i);
  const V3<Lanes> w_i = simd::load3(p.omega, i);
  const V3<Lanes> w_j = simd::load3(p.omega, j);
  const Lanes r_i = lanes([&](int l) AGGFIT_INLINE { return p.radius[i[l]]; });
  const Lanes r_j = lanes([&](int l) AGGFIT_INLINE { return p.radius[j[l]]; });
  bond_math::State<Lanes> s;
  const BondState* in[4];
  for (int l = 0; l < 4; ++l) in[l] = &table.state[bond[l]];
  s.length0 = lanes([&](int l) AGGFIT_INLINE { return in[l]->length0; });
  s.inv_length0 = lanes([&](int l) AGGFIT_INLINE { return in[l]->inv_length0; });
  s.normal_force = lanes([&](int l) AGGFIT_INLINE { return in[l]->normal_force; });
  s.twist = lanes([&](int l) AGGFIT_INLINE { return in[l]->twist_moment; });
  s.shear = simd::load3([&](int l) AGGFIT_INLINE { return &in[l]->shear_force.x; });
  s.bend = simd::load3([&](int l) AGGFIT_INLINE { return &in[l]->bend_moment.x; });
  s.normal_prev = simd::load3([&](int l) AGGFIT_INLINE { return &in[l]->normal_prev.x; });
  bond_math::Kinematics<Lanes> k;
  bond_math::kinematics(dx, dv, w_i, w_j, r_i, r_j, k);
  k.m_eff = Lanes{0, 0, 0, 0};
  if (law.params().damping_ratio > 0.0) {
    k.m_eff = lanes([&](int l) AGGFIT_INLINE {
      return p.mass[i[l]] * p.mass[j[l]] / (p.mass[i[l]] + p.mass[j[l]]);
    });
  }
  bond_math::Out<Lanes> o;
  bond_math::step(law.constants(), dt, k, s, o);
  for (int l = 0; l < count; ++l) {  // scatter and decide breakage per bond
    BondState& st = table.state[bond[l]];
    st.normal_force = s.normal_force[l];
    st.twist_moment = s.twist[l];
    store_lane(&st.shear_force.x, s.shear, l);
    store_lane(&st.bend_moment.x, s.bend, l);
    store_lane(&st.normal_prev.x, s.normal_prev, l);
    // The loads go straight into out[l] in pairs (see simd::store3): a local PairLoad copied
    // afterwards stalled on store-to-load forwarding.
    PairLoad& load = out[l].load;
    store_lane(&load.force_i.x, o.force_i, l);
    store_lane(&load.torque_i.x, o.torque_i, l);
    store_lane(&load.torque_j.x, o.torque_j, l);
    load.normal_elastic = 0.0;
    simd::store2(&load.damping_loss, o.damping_loss[l], 0.0);
    load.rolling_loss = 0.0;
    const double room = o.room[l];
    if (law.clearly_intact(room, o.m2[l], o.t2w2[l])) {
      out[l].broken = BondBreakMode::kIntact;  // far from breaking: the common case
      out[l].released_energy = 0.0;
      continue;
    }
    const PairLoad copy = load;
    out[l] = law.finish(st, room, o.m2[l], o.t2w2[l], o.v_n[l], get(o.v_t, l), o.w_n[l],
                        get(o.w_rel, l), dt, copy);
  }
}

}  // namespace aggfit
