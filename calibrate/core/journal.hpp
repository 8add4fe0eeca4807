// The journal of a study (calibration or sweep): every finished candidate with its
// parameters, seeds, status, curve, features, objective and wall time. It is the cache: a
// candidate whose key is in it is never run again, so a killed study resumes from it. Written
// as DIR/journal.h5, replaced atomically after every candidate (write a temporary file, then
// rename), so a kill at any moment leaves the last complete journal. Entries are kept in
// canonical order (Candidate::order), not in order of arrival. Thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/core/objective.hpp"

namespace aggfit {

struct JournalEntry {
  std::uint64_t key = 0;
  Candidate candidate;
  Evaluation evaluation;
};

class Journal {
 public:
  // Opens `path` (read if it exists) for a study over `parameter_paths`. A journal of another
  // study (different model config hash or parameters) is a ConfigError: it is never
  // overwritten. `path` empty: in memory only.
  Journal(std::string path, std::uint64_t config_hash, std::vector<std::string> parameter_paths,
          std::string code_version);

  std::optional<Evaluation> find(std::uint64_t key) const;
  // Records a finished candidate (not "cancelled") and rewrites the file.
  void add(std::uint64_t key, const Candidate& c, const Evaluation& e);
  // Several at once (a candidate and its seeds' runs), the file rewritten once.
  void add(std::vector<JournalEntry> entries);
  std::vector<JournalEntry> entries() const;  // canonical order
  std::vector<std::uint64_t> keys() const;    // the entries' keys, without copying them
  std::size_t size() const;
  std::size_t loaded() const { return loaded_; }  // entries found at open

  // Reads a journal file as it is (aggfit report). Throws DataFormatError.
  static std::vector<JournalEntry> read(const std::string& path, std::vector<std::string>* paths);

 private:
  void write_locked() const;

  std::string path_;
  std::uint64_t config_hash_;
  std::vector<std::string> paths_;
  std::string version_;
  mutable std::mutex mutex_;
  std::map<std::uint64_t, JournalEntry> by_key_;
  std::size_t loaded_ = 0;
};

}  // namespace aggfit
