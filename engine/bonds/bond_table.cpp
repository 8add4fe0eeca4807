#include "engine/bonds/bond_table.hpp"

#include <algorithm>
#include <cassert>
#include <numeric>

#include "engine/neighbor/neighbor_list.hpp"

namespace aggfit {

std::size_t BondTable::create(const Particles& p, double create_gap, std::uint64_t step) {
  *this = BondTable{};
  NeighborList nl;
  NeighborList::Options o;
  // Listed pairs have gap < skin; the factor keeps gap == create_gap in.
  o.skin = create_gap > 0.0 ? create_gap * (1.0 + 1e-9) : 1e-300;
  nl.build(p, o);
  for (std::size_t q = 0; q < nl.pair_count(); ++q) {
    const std::size_t a = nl.first(q), b = nl.second(q);
    const double gap = norm(p.position[b] - p.position[a]) - p.radius[a] - p.radius[b];
    if (gap <= create_gap) add(p, a, b, step);
  }
  finish(p);
  return size();
}

void BondTable::add(const Particles& p, std::size_t a, std::size_t b, std::uint64_t step) {
  if (p.id[a] > p.id[b]) std::swap(a, b);
  assert(p.id[a] != p.id[b]);
  const Vec3 dx = p.position[b] - p.position[a];
  const double l0 = norm(dx);  // L0 is the centre distance, never the surface gap (MODEL.md §3)
  const BondState s = BondState::at_rest(l0, dx * (1.0 / l0));
  id_i.push_back(p.id[a]);
  id_j.push_back(p.id[b]);
  index_i.push_back(static_cast<std::uint32_t>(a));
  index_j.push_back(static_cast<std::uint32_t>(b));
  state.push_back(s);
  created_step.push_back(step);
  intact.push_back(1);
  broken_step.push_back(0);
  mode.push_back(BondBreakMode::kIntact);
  broken_at.emplace_back();
  ++intact_;
}

void BondTable::finish(const Particles& p) {
  std::vector<std::size_t> order(size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t u, std::size_t v) {
    return id_i[u] != id_i[v] ? id_i[u] < id_i[v] : id_j[u] < id_j[v];
  });
  reorder(order);
  remap(p);
}

void BondTable::sort_by_rank(const Particles& p) {
  remap(p);  // order_ by the current ranks
  reorder(std::vector<std::size_t>(order_.begin(), order_.end()));
  remap(p);  // order_ is now 0, 1, 2, ...
}

void BondTable::reorder(const std::vector<std::size_t>& order) {
  auto apply = [&](auto& column) {
    std::remove_reference_t<decltype(column)> out;
    out.reserve(column.size());
    for (std::size_t k : order) out.push_back(column[k]);
    column.swap(out);
  };
  apply(id_i);
  apply(id_j);
  apply(state);
  apply(created_step);
  apply(intact);
  apply(broken_step);
  apply(mode);
  apply(broken_at);
}

void BondTable::remap(const Particles& p) {
  ParticleId max_id = 0;
  for (ParticleId id : p.id) max_id = std::max(max_id, id);
  std::vector<std::uint32_t> index(static_cast<std::size_t>(max_id) + 1, UINT32_MAX);
  for (std::size_t a = 0; a < p.size(); ++a) index[p.id[a]] = static_cast<std::uint32_t>(a);
  index_i.resize(size());
  index_j.resize(size());
  for (std::size_t b = 0; b < size(); ++b) {
    index_i[b] = index[id_i[b]];
    index_j[b] = index[id_j[b]];
    assert(index_i[b] != UINT32_MAX && index_j[b] != UINT32_MAX);
  }
  // The summation order: bonds by (lower rank, higher rank) of their ends. Incidence sorted by
  // partner rank: walking that order, a particle meets first the bonds where it is the higher
  // end (partners by rank), then those where it is the lower end (partners by rank).
  order_.resize(size());
  std::vector<std::uint64_t> key(size());
  for (std::size_t b = 0; b < size(); ++b) {
    const std::uint64_t u = p.rank[index_i[b]], v = p.rank[index_j[b]];
    key[b] = u < v ? (u << 32) | v : (v << 32) | u;
    order_[b] = static_cast<std::uint32_t>(b);
  }
  std::sort(order_.begin(), order_.end(),
            [&](std::uint32_t u, std::uint32_t v) { return key[u] < key[v]; });
  incidence_offsets_.assign(p.size() + 1, 0);
  for (std::size_t b = 0; b < size(); ++b) {
    ++incidence_offsets_[index_i[b] + 1];
    ++incidence_offsets_[index_j[b] + 1];
  }
  for (std::size_t a = 0; a < p.size(); ++a) incidence_offsets_[a + 1] += incidence_offsets_[a];
  incidence_.resize(2 * size());
  std::vector<std::size_t> fill(incidence_offsets_.begin(), incidence_offsets_.end() - 1);
  auto higher_end = [&](std::uint32_t b) {
    return p.rank[index_i[b]] > p.rank[index_j[b]] ? index_i[b] : index_j[b];
  };
  auto lower_end = [&](std::uint32_t b) {
    return p.rank[index_i[b]] > p.rank[index_j[b]] ? index_j[b] : index_i[b];
  };
  for (std::uint32_t b : order_) incidence_[fill[higher_end(b)]++] = b;
  for (std::uint32_t b : order_) incidence_[fill[lower_end(b)]++] = b;
}

void BondTable::mark_broken(std::size_t b, BondBreakMode m, std::uint64_t step, const Vec3& where) {
  assert(intact[b]);
  intact[b] = 0;
  mode[b] = m;
  broken_step[b] = step;
  broken_at[b] = where;
  --intact_;
}

double BondTable::coordination_number(std::size_t particles) const {
  return particles == 0 ? 0.0 : 2.0 * static_cast<double>(intact_) / static_cast<double>(particles);
}

}  // namespace aggfit
