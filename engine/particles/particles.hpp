// Particle store: structure of arrays with stable IDs separate from storage order (HOOMD tags,
// Cabana slices). All quantities SI. Storage index is an implementation detail: nothing that
// outlives a step (contact history, bonds, outputs) is keyed by it.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

using ParticleId = std::uint32_t;

struct Particles {
  std::vector<ParticleId> id;           // stable, unique
  std::vector<Vec3> position;           // m
  std::vector<Vec3> velocity;           // m/s
  std::vector<Vec3> omega;              // angular velocity, rad/s
  std::vector<Vec3> force;              // N, total on the particle after the force compute
  std::vector<Vec3> torque;             // N m, about the particle centre
  std::vector<double> radius;           // m
  std::vector<double> mass;             // kg
  std::vector<double> inertia;          // kg m^2, solid sphere 2/5 m R^2
  std::vector<std::uint16_t> material;  // index into the system's material table
  std::vector<std::uint8_t> fixed;  // 1: kinematic, keeps its velocity and spin (clamps, drives)
  // The engine's summation order, 0 .. size-1: pairs, bonds and force sums run in rank order, so
  // results do not depend on storage order or threads. add() ranks in insertion order;
  // System::initialize() re-ranks in spatial order (a particle's neighbors get nearby ranks,
  // so the one-thread force pass walks memory locally whatever the IDs).
  std::vector<std::uint32_t> rank;

  std::size_t size() const { return id.size(); }

  // Appends a solid sphere of the given density. Returns its storage index.
  std::size_t add(ParticleId pid, const Vec3& x, double r, double density, std::uint16_t mat = 0,
                  const Vec3& v = {}, const Vec3& w = {});

  // Storage indices sorted by ID: the fixed order of every global reduction.
  std::vector<std::size_t> id_order() const;
  // Storage indices sorted by rank.
  std::vector<std::size_t> rank_order() const;
  // Reorders storage: new index k holds what old index order[k] held.
  void permute(const std::vector<std::size_t>& order);
  // Storage index of a particle ID (linear search: for tests and setup, not for loops).
  std::size_t index_of(ParticleId pid) const;

  // Largest and smallest radius (0 when empty).
  double max_radius() const;
  double min_radius() const;
};

}  // namespace aggfit
