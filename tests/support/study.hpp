// A study's output directory from a test: summary.json, the journal's entry count (0 while no
// journal exists or while it cannot be read) and waiting for it to grow.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/io/hdf5_file.hpp"
#include "tests/support/cli.hpp"

namespace aggfit::testing {

inline nlohmann::json summary(const std::filesystem::path& dir) {
  return nlohmann::json::parse(read_all(dir / "summary.json"));
}

inline std::size_t journal_entries(const std::filesystem::path& dir) {
  try {
    Hdf5File f((dir / "journal.h5").string(), Hdf5File::Mode::kRead);
    return f.read_integers("/key").size();
  } catch (const std::exception&) {
    return 0;
  }
}

// Waits (at most a minute) until the study in `dir` has journaled at least `count` candidates.
inline void wait_for_journal(const std::filesystem::path& dir, std::size_t count) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (journal_entries(dir) < count && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

}  // namespace aggfit::testing
