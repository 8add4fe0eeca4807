// Outputs appear complete or not at all; an earlier run's files survive a failed run.
#include "engine/io/output_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  return dir;
}

TEST(OutputDir, CommitPublishesAllFiles) {
  const fs::path dir = fresh_dir("aggfit_out_commit") / "nested";
  {
    OutputDir out(dir.string());
    out.write_text("a.txt", "alpha");
    out.write_text("b.txt", "beta");
    EXPECT_FALSE(fs::exists(dir / "a.txt")) << "not visible before commit";
    out.commit();
  }
  EXPECT_EQ(read(dir / "a.txt"), "alpha");
  EXPECT_EQ(read(dir / "b.txt"), "beta");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

TEST(OutputDir, FailureLeavesNoPartialFileAndKeepsTheOldOnes) {
  const fs::path dir = fresh_dir("aggfit_out_fail");
  {
    OutputDir out(dir.string());
    out.write_text("summary.json", "old");
    out.commit();
  }
  try {
    OutputDir out(dir.string());
    out.write_text("summary.json", "new but the run fails");
    throw std::runtime_error("simulated failure");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read(dir / "summary.json"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
      << "no staging file left behind";
}

TEST(OutputDir, UncreatableDirectoryIsAnError) {
  const fs::path file = fresh_dir("aggfit_out_file");
  std::ofstream(file.string()) << "x";
  EXPECT_THROW(OutputDir((file / "sub").string()), std::runtime_error);
}

}  // namespace
}  // namespace aggfit::testing
