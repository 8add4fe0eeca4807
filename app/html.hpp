// Small helpers of the HTML reports: escaping, number formatting, gnuplot plots as inline SVG.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aggfit::cli::html {

std::string escape(const std::string& s);
std::string g(double v);  // "%.4g", "–" for non-finite
bool have_gnuplot();      // an executable gnuplot on PATH

// A private scratch directory for the plots (mkdtemp in $TMPDIR: a fresh name, mode 0700, so
// nothing planted there is followed), removed with everything in it on every path out.
class ScratchDir {
 public:
  ScratchDir();  // throws IoError if it cannot be made
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Runs gnuplot (no shell: an argument vector, in `work`, on files named from `name`, which
// must be a plain word) on a script whose data blocks are inline; returns the SVG element
// (empty on failure).
std::string plot(const std::filesystem::path& work, const std::string& name,
                 const std::string& script);
// A gnuplot inline data block $name from columns (NaN for missing).
std::string block(const std::string& name, const std::vector<std::vector<double>>& columns);

}  // namespace aggfit::cli::html
