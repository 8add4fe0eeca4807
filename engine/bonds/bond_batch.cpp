#include "engine/bonds/bond_batch.hpp"

#include <cassert>

#include "engine/bonds/bond_math.hpp"

namespace aggfit {
namespace {

using bond_math::Lanes;
using bond_math::V3;

// Gathers four values (or Vec3s) into lanes. Everything that takes or returns lanes by value
// must be inlined into the kernel: its AVX2 clone and a default-target helper would disagree on
// how a 32-byte vector is returned (GCC's -Wpsabi note), which breaks unoptimized builds.
struct Gather {
  double v[4];
  [[gnu::always_inline]] Lanes lanes() const { return Lanes{v[0], v[1], v[2], v[3]}; }
};
struct Gather3 {
  Gather x, y, z;
  [[gnu::always_inline]] void set(int l, const Vec3& a) {
    x.v[l] = a.x;
    y.v[l] = a.y;
    z.v[l] = a.z;
  }
  [[gnu::always_inline]] V3<Lanes> lanes() const { return {x.lanes(), y.lanes(), z.lanes()}; }
};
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
  Gather3 dx, dv, w_i, w_j, shear, bend, normal_prev;
  Gather r_i, r_j, length0, inv_length0, normal_force, twist, m_eff{};
  const bool damped = law.params().damping_ratio > 0.0;
  for (int l = 0; l < 4; ++l) {
    dx.set(l, p.position[j[l]] - p.position[i[l]]);
    dv.set(l, p.velocity[j[l]] - p.velocity[i[l]]);
    w_i.set(l, p.omega[i[l]]);
    w_j.set(l, p.omega[j[l]]);
    r_i.v[l] = p.radius[i[l]];
    r_j.v[l] = p.radius[j[l]];
    m_eff.v[l] = damped ? p.mass[i[l]] * p.mass[j[l]] / (p.mass[i[l]] + p.mass[j[l]]) : 0.0;
    const BondState& in = table.state[bond[l]];
    length0.v[l] = in.length0;
    inv_length0.v[l] = in.inv_length0;
    normal_force.v[l] = in.normal_force;
    twist.v[l] = in.twist_moment;
    shear.set(l, in.shear_force);
    bend.set(l, in.bend_moment);
    normal_prev.set(l, in.normal_prev);
  }
  bond_math::State<Lanes> s{length0.lanes(),    inv_length0.lanes(), normal_force.lanes(),
                            twist.lanes(),      shear.lanes(),       bend.lanes(),
                            normal_prev.lanes()};
  bond_math::Kinematics<Lanes> k;
  bond_math::kinematics(dx.lanes(), dv.lanes(), w_i.lanes(), w_j.lanes(), r_i.lanes(), r_j.lanes(),
                        k);
  k.m_eff = m_eff.lanes();
  bond_math::Out<Lanes> o;
  bond_math::step(law.constants(), dt, k, s, o);
  for (int l = 0; l < count; ++l) {  // scatter and decide breakage per bond
    BondState& st = table.state[bond[l]];
    st.normal_force = s.normal_force[l];
    st.twist_moment = s.twist[l];
    st.shear_force = get(s.shear, l);
    st.bend_moment = get(s.bend, l);
    st.normal_prev = get(s.normal_prev, l);
    const PairLoad load{get(o.force_i, l), get(o.torque_i, l), get(o.torque_j, l)};
    const double room = o.room[l], tau_max = law.constants().tau_max;
    if (room > 0.0 && o.m2[l] <= room * room && o.t2w2[l] <= tau_max * tau_max) {
      out[l].broken = BondBreakMode::kIntact;  // far from breaking: the common case
      out[l].load = load;
      continue;
    }
    out[l] = law.finish(st, room, o.m2[l], o.t2w2[l], o.v_n[l], get(o.v_t, l), o.w_n[l],
                        get(o.w_rel, l), dt, load);
  }
}

}  // namespace aggfit
