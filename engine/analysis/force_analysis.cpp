#include "engine/analysis/force_analysis.hpp"

#include <cmath>
#include <numbers>
#include <unordered_map>

namespace aggfit {

Snapshot take_snapshot(const System& s, const std::string& label, double h, const Vec3& axis) {
  Snapshot out;
  out.label = label;
  out.h = h;
  out.time = s.time();
  out.axis = axis;
  const Particles& p = s.particles();
  const std::vector<std::size_t> order = p.id_order();
  std::unordered_map<ParticleId, std::size_t> slot;
  slot.reserve(order.size());
  for (std::size_t a : order) {
    slot[p.id[a]] = out.id.size();
    out.id.push_back(p.id[a]);
    out.position.push_back(p.position[a]);
    out.velocity.push_back(p.velocity[a]);
    out.radius.push_back(p.radius[a]);
  }
  const std::size_t n = out.id.size();
  out.force_sum.assign(n, 0.0);
  out.stress.assign(9 * n, 0.0);
  out.interactions = s.interaction_forces();
  auto add = [&](std::size_t k, const Vec3& f, const Vec3& point) {
    out.force_sum[k] += norm(f);
    const Vec3 l = point - out.position[k];
    const double fv[3] = {f.x, f.y, f.z}, lv[3] = {l.x, l.y, l.z};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out.stress[9 * k + 3 * r + c] += fv[r] * lv[c];
  };
  for (const InteractionForce& f : out.interactions) {
    add(slot[f.id_i], f.force_i, f.contact_point);
    if (f.wall < 0) add(slot[f.id_j], -f.force_i, f.contact_point);
  }
  out.stress_radial.resize(n);
  out.stress_hoop.resize(n);
  out.stress_axial.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(out.radius[k], 3);
    double* sig = &out.stress[9 * k];
    for (int e = 0; e < 9; ++e) sig[e] /= volume;
    const double dx = out.position[k].x - axis.x, dy = out.position[k].y - axis.y;
    const double rho = std::hypot(dx, dy);
    const double c = rho > 0 ? dx / rho : 1.0, sn = rho > 0 ? dy / rho : 0.0;
    // e_r = (c, s, 0), e_theta = (-s, c, 0); symmetric part of the tensor.
    auto comp = [&](double ax, double ay, double bx, double by) {
      return 0.5 * (ax * (sig[0] * bx + sig[1] * by) + ay * (sig[3] * bx + sig[4] * by) +
                    bx * (sig[0] * ax + sig[1] * ay) + by * (sig[3] * ax + sig[4] * ay));
    };
    out.stress_radial[k] = comp(c, sn, c, sn);
    out.stress_hoop[k] = comp(-sn, c, -sn, c);
    out.stress_axial[k] = sig[8];
  }
  const BondTable& bt = s.bonds();
  for (std::size_t b = 0; b < bt.size(); ++b) {
    out.bond_a.push_back(static_cast<std::int64_t>(slot[bt.id_i[b]]));
    out.bond_b.push_back(static_cast<std::int64_t>(slot[bt.id_j[b]]));
    out.bond_intact.push_back(bt.intact[b]);
    out.bond_normal_force.push_back(bt.intact[b] ? bt.state[b].normal_force : 0.0);
  }
  return out;
}

std::vector<LayerProfile> layer_forces(const Snapshot& s, double punch_z, double aggregate_radius,
                                       double spacing, int layers, double reference_force) {
  std::vector<LayerProfile> out;
  const double scale = reference_force > 0 ? 1.0 / reference_force : 1.0;
  for (int k = 1; k <= layers; ++k) {
    LayerProfile layer;
    layer.depth = k * spacing * aggregate_radius;
    const double z = punch_z - layer.depth;
    for (std::size_t a = 0; a < s.id.size(); ++a) {
      if (std::fabs(s.position[a].z - z) > s.radius[a]) continue;  // the slice cuts it
      layer.radius.push_back(std::hypot(s.position[a].x - s.axis.x, s.position[a].y - s.axis.y));
      layer.force.push_back(s.force_sum[a] * scale);
    }
    out.push_back(std::move(layer));
  }
  return out;
}

RadialProfile radial_forces(const Snapshot& s, double bin) {
  RadialProfile out;
  std::vector<double> sum;
  for (const InteractionForce& f : s.interactions) {
    if (f.wall >= 0) continue;
    const double x = f.contact_point.x - s.axis.x, y = f.contact_point.y - s.axis.y;
    const double rho = std::hypot(x, y);
    const double fxy = std::hypot(f.force_i.x, f.force_i.y);
    if (fxy == 0.0) continue;
    const double alpha = std::atan2(y, x), beta = std::atan2(f.force_i.y, f.force_i.x);
    const double ft = fxy * std::fabs(std::cos(beta - alpha - 0.5 * std::numbers::pi));
    const auto k = static_cast<std::size_t>(rho / bin);
    if (k >= sum.size()) {
      sum.resize(k + 1, 0.0);
      out.count.resize(k + 1, 0);
    }
    sum[k] += ft;
    ++out.count[k];
  }
  for (std::size_t k = 0; k < sum.size(); ++k) {
    out.radius.push_back((k + 0.5) * bin);
    out.mean_force.push_back(out.count[k] > 0 ? sum[k] / static_cast<double>(out.count[k]) : 0.0);
  }
  return out;
}

}  // namespace aggfit
