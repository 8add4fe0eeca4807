// A study's output directory from a test: summary.json and the journal's entry count (the
// count is 0 while no journal exists or while it cannot be read).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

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

}  // namespace aggfit::testing
