// An output directory whose files appear all at once or not at all. Each file is written to a
// hidden staging name of this process and renamed into place on commit(); if the run fails
// before that, the destructor removes the staged files, so DIR never holds a half-written
// result and files of an earlier run are only replaced by complete new ones.
//
// A run holds DIR's lock (flock on DIR/.aggfit.lock, released by the kernel when the process
// ends, however it ends) from construction to destruction: a second run into DIR is refused in
// one line, or waits for the first with `wait`. Holding the lock, the constructor removes what
// killed runs left (staging files and temporaries: no live run can own them).
#pragma once

#include <string>
#include <vector>

namespace aggfit {

class OutputDir {
 public:
  enum class Lock { kExclusive, kWait, kNone };
  // Creates `path` (and parents) if missing and takes its lock. Throws IoError if it cannot or
  // if another run holds the lock (kExclusive). kNone (aggfit report: a reader beside a
  // running calibration) takes no lock and removes nothing.
  explicit OutputDir(std::string path, Lock lock = Lock::kExclusive);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::string& path() const { return path_; }
  // Staging path for `name`; write the file there (Hdf5File writes it at close()).
  std::string stage(const std::string& name);
  // Writes `content` to the staging file of `name` (checked and synced; throws IoError).
  void write_text(const std::string& name, const std::string& content);
  // Renames every staged file to its final name and syncs the directory. Throws IoError if a
  // staged file is missing (a writer that did not close) or a rename fails.
  void commit();
  // Final path of `name`.
  std::string final_path(const std::string& name) const;

 private:
  std::string staging_path(const std::string& name) const;

  std::string path_;
  std::vector<std::string> staged_;  // names
  bool committed_ = false;
  int lock_fd_ = -1;
};

}  // namespace aggfit
