// The MPI backend's wire format (docs/cluster.md), without MPI, so that it is tested in every
// build: byte buffers of fixed-width fields in native byte order (one binary on a homogeneous
// cluster), strings and vectors with a 64-bit count. Each message body's fields are listed once
// for both directions (candidate_fields, seed_run_fields). A truncated or corrupt buffer throws
// std::runtime_error; a corrupt count cannot allocate without bound.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibrate/core/objective.hpp"

namespace aggfit::mpi {

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    append(&v, sizeof(T));
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    append(s.data(), s.size());
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) put(x);
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  void append(const void* p, std::size_t n) {
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    if (n) std::memcpy(bytes_.data() + at, p, n);
  }
  std::vector<char> bytes_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& b) : b_(b) {}
  template <class T>
  void get(T& v) {
    need(sizeof(T));
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    need(n);
    s.assign(b_.data() + at_, n);
    at_ += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    std::uint64_t n = 0;
    get(n);
    need(n);  // at least a byte each: a corrupt count cannot allocate without bound
    v.resize(n);
    for (T& x : v) get(x);
  }

 private:
  void need(std::size_t n) const {
    if (b_.size() - at_ < n) throw std::runtime_error("aggfit mpi: truncated message");
  }
  const std::vector<char>& b_;
  std::size_t at_ = 0;
};

// The fields of a message body, listed once for both directions: `io` is a Writer's put or a
// Reader's get.
template <class IO, class C>
void candidate_fields(IO&& io, C& c) {
  io(c.x);
  io(c.seeds);
  io(c.phase);
  io(c.order);
}
template <class IO, class R>
void seed_run_fields(IO&& io, R& r) {
  io(r.error);
  io(r.loading);
  io(r.unloading);
  io(r.f_max);
  io(r.e_el);
  io(r.e_pl);
  io(r.breakage_ratio);
  io(r.breakage_force);
  io(r.intact);
  io(r.kinetic_to_work);
  io(r.unrelaxed_holds);
  io(r.drift);
  io(r.unconverged_start);
  io(r.wall_seconds);
}
inline void put(Writer& w, const Candidate& c) {
  candidate_fields([&](const auto& v) { w.put(v); }, c);
}
inline void get(Reader& r, Candidate& c) {
  candidate_fields([&](auto& v) { r.get(v); }, c);
}
inline void put(Writer& w, const SeedRun& run) {
  seed_run_fields([&](const auto& v) { w.put(v); }, run);
}
inline void get(Reader& r, SeedRun& run) {
  seed_run_fields([&](auto& v) { r.get(v); }, run);
}

}  // namespace aggfit::mpi
