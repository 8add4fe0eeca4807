#include "engine/particles/particles.hpp"

#include <algorithm>
#include <cassert>
#include <numbers>
#include <numeric>

namespace aggfit {

std::size_t Particles::add(ParticleId pid, const Vec3& x, double r, double density,
                           std::uint16_t mat, const Vec3& v, const Vec3& w) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  id.push_back(pid);
  position.push_back(x);
  velocity.push_back(v);
  omega.push_back(w);
  force.emplace_back();
  torque.emplace_back();
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  material.push_back(mat);
  fixed.push_back(0);
  rank.push_back(static_cast<std::uint32_t>(rank.size()));
  return id.size() - 1;
}

std::vector<std::size_t> Particles::id_order() const {
  std::vector<std::size_t> order(size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  return order;
}

std::vector<std::size_t> Particles::rank_order() const {
  std::vector<std::size_t> order(size());
  for (std::size_t a = 0; a < size(); ++a) order[rank[a]] = a;
  return order;
}

namespace {
template <typename T>
void apply(std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void Particles::permute(const std::vector<std::size_t>& order) {
  assert(order.size() == size());
  apply(id, order);
  apply(position, order);
  apply(velocity, order);
  apply(omega, order);
  apply(force, order);
  apply(torque, order);
  apply(radius, order);
  apply(mass, order);
  apply(inertia, order);
  apply(material, order);
  apply(fixed, order);
  apply(rank, order);
}

std::size_t Particles::index_of(ParticleId pid) const {
  auto it = std::find(id.begin(), id.end(), pid);
  assert(it != id.end());
  return static_cast<std::size_t>(it - id.begin());
}

double Particles::max_radius() const {
  return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

double Particles::min_radius() const {
  return radius.empty() ? 0.0 : *std::min_element(radius.begin(), radius.end());
}

}  // namespace aggfit
