#include "engine/bonds/bond_batch.hpp"

#include <cassert>

#include "engine/bonds/bond_math.hpp"

namespace aggfit {
namespace {

using bond_math::Lanes;
using bond_math::V3;

// Lane l of a vector of Vec3 components.
inline void put(V3<Lanes>& v, int l, const Vec3& x) {
  v.x[l] = x.x;
  v.y[l] = x.y;
  v.z[l] = x.z;
}
inline Vec3 get(const V3<Lanes>& v, int l) { return {v.x[l], v.y[l], v.z[l]}; }

}  // namespace

__attribute__((target_clones("avx2", "default"))) void evaluate_bond_batch(
    const SolidBond& law, const Particles& p, BondTable& table, const std::uint32_t* list,
    int count, double dt, BondResult* out) {
  assert(count >= 1 && count <= 4);
  V3<Lanes> dx, dv, w_i, w_j;
  Lanes r_i, r_j, m_eff = {0, 0, 0, 0};
  bond_math::State<Lanes> s;
  const bool damped = law.params().damping_ratio > 0.0;
  for (int l = 0; l < 4; ++l) {  // gather; spare lanes repeat the last bond
    const std::uint32_t b = list[l < count ? l : count - 1];
    const std::uint32_t i = table.index_i[b], j = table.index_j[b];
    put(dx, l, p.position[j] - p.position[i]);
    put(dv, l, p.velocity[j] - p.velocity[i]);
    put(w_i, l, p.omega[i]);
    put(w_j, l, p.omega[j]);
    r_i[l] = p.radius[i];
    r_j[l] = p.radius[j];
    if (damped) m_eff[l] = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    const BondState& st = table.state[b];
    s.length0[l] = st.length0;
    s.inv_length0[l] = st.inv_length0;
    s.normal_force[l] = st.normal_force;
    s.twist[l] = st.twist_moment;
    put(s.shear, l, st.shear_force);
    put(s.bend, l, st.bend_moment);
    put(s.normal_prev, l, st.normal_prev);
  }
  bond_math::Kinematics<Lanes> k;
  bond_math::kinematics(dx, dv, w_i, w_j, r_i, r_j, k);
  k.m_eff = m_eff;
  bond_math::Out<Lanes> o;
  bond_math::step(law.constants(), dt, k, s, o);
  for (int l = 0; l < count; ++l) {  // scatter and decide breakage per bond
    BondState& st = table.state[list[l]];
    st.normal_force = s.normal_force[l];
    st.twist_moment = s.twist[l];
    st.shear_force = get(s.shear, l);
    st.bend_moment = get(s.bend, l);
    st.normal_prev = get(s.normal_prev, l);
    out[l] = law.finish(st, o.room[l], o.m2[l], o.t2w2[l], o.v_n[l], get(o.v_t, l), o.w_n[l],
                        get(o.w_rel, l), dt,
                        {get(o.force_i, l), get(o.torque_i, l), get(o.torque_j, l)});
  }
}

}  // namespace aggfit
