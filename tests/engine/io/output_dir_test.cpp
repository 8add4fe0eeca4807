// Outputs appear complete or not at all; an earlier run's files survive a failed run.
#include "engine/io/output_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/core/errors.hpp"
#include "tests/support/cli.hpp"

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
  EXPECT_EQ(output_file_count(dir), 2);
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
  EXPECT_EQ(output_file_count(dir), 1) << "no staging file left behind";
}

TEST(OutputDir, UncreatableDirectoryIsAnError) {
  const fs::path file = fresh_dir("aggfit_out_file");
  std::ofstream(file.string()) << "x";
  EXPECT_THROW(OutputDir((file / "sub").string()), std::runtime_error);
}

TEST(OutputDir, ASecondRunIntoTheDirectoryIsRefusedWhileTheFirstHoldsIt) {
  const fs::path dir = fresh_dir("aggfit_out_lock");
  {
    OutputDir first(dir.string());
    try {
      OutputDir second(dir.string());
      FAIL() << "two runs into one directory";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("another aggfit run"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    }
    OutputDir reader(dir.string(), OutputDir::Lock::kNone);  // aggfit report beside it
  }
  OutputDir after(dir.string());  // released with the first
}

TEST(OutputDir, WhatAKilledRunLeftIsRemovedAndResultsAreKept) {
  const fs::path dir = fresh_dir("aggfit_out_stale");
  fs::create_directories(dir);
  for (const char* n : {".run.h5.4242.partial", ".journal.h5.4242.7.tmp", "journal.h5.tmp",
                        "summary.json", "run.partial.h5"})
    std::ofstream(dir / n) << "x";
  { OutputDir out(dir.string()); }
  EXPECT_FALSE(fs::exists(dir / ".run.h5.4242.partial"));
  EXPECT_FALSE(fs::exists(dir / ".journal.h5.4242.7.tmp"));
  EXPECT_FALSE(fs::exists(dir / "journal.h5.tmp"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "run.partial.h5"));  // a killed indentation's record, kept
}

TEST(OutputDir, AnOutputPathThatIsAFileIsAnOutputError) {
  const fs::path dir = fresh_dir("aggfit_out_file");
  fs::create_directories(dir);
  std::ofstream(dir / "plain") << "x";
  EXPECT_THROW(OutputDir((dir / "plain").string()), IoError);
}

}  // namespace
}  // namespace aggfit::testing
