// An output directory whose files appear all at once or not at all. Each file is written to a
// hidden staging name and renamed into place on commit(); if the run fails before that, the
// destructor removes the staged files, so DIR never holds a half-written result and files of
// an earlier run are only replaced by complete new ones.
#pragma once

#include <string>
#include <vector>

namespace aggfit {

class OutputDir {
 public:
  // Creates `path` (and parents) if missing. Throws std::runtime_error if it cannot.
  explicit OutputDir(std::string path);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::string& path() const { return path_; }
  // Staging path for `name`; write the file there.
  std::string stage(const std::string& name);
  // Writes `content` to the staging file of `name`.
  void write_text(const std::string& name, const std::string& content);
  // Renames every staged file to its final name.
  void commit();
  // Final path of `name`.
  std::string final_path(const std::string& name) const;

 private:
  std::string path_;
  std::vector<std::string> staged_;  // names
  bool committed_ = false;
};

}  // namespace aggfit
