// The Hertz–Mindlin contact slot's per-contact state (MODEL.md §2, §6): what the engine keeps
// for each contact between steps, for particle pairs (one entry per listed pair) and for
// particle–wall pairs (one per particle and wall). The law that advances it is HertzMindlin
// (contact_math.hpp, written once for one contact and for batches of four); this file owns only
// the state and its life cycle: a contact that opens deletes its history, and the energy its
// tangential spring still held is lost to friction.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/contact/hertz_mindlin.hpp"

namespace aggfit {

struct ContactStates {
  std::vector<Vec3> history;          // tangential displacement, m
  std::vector<ContactMemory> memory;  // the budget's memory of the last step
  std::vector<std::uint8_t> active;  // 1: the contact is alive (pairs) or exchanges a force (walls)

  std::size_t size() const { return active.size(); }
  void assign(std::size_t n) {
    history.assign(n, Vec3{});
    memory.assign(n, ContactMemory{});
    active.assign(n, 0);
  }
  // Forgets contact k's history (MODEL.md §2: it is deleted when the contact opens) and returns
  // the energy its tangential spring held, which the ledger books as friction, J.
  double release(std::size_t k) {
    const double lost = memory[k].spring_energy;
    history[k] = Vec3{};
    memory[k] = ContactMemory{};
    return lost;
  }
  std::size_t count() const {
    std::size_t c = 0;
    for (const std::uint8_t a : active) c += a == 1;
    return c;
  }
};

}  // namespace aggfit
