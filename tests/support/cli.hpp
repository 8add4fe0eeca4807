// Running the aggfit binary from a test: per-test temporary paths, exit code, stdout, stderr.
// Header-only because AGGFIT_BINARY is defined per test executable.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace aggfit::testing {

struct CliRun {
  int code = -1;
  std::string out, err;
};

// A path in a directory of the current test's own (ctest runs tests in parallel processes).
// The directory is emptied the first time a process asks for it, so what an earlier run (or an
// earlier build, with another schema) left there cannot change this one.
inline std::filesystem::path test_temp(const std::string& prefix, const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + std::string(info->test_suite_name()) + "." + std::string(info->name()));
  static std::set<std::string> emptied;
  if (emptied.insert(dir.string()).second) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir / name;
}

// `aggfit simulate`'s smallest scene: 60 particles dropped onto a substrate under a strong
// body force, with a lid that moves down and back (0.2 s of a core).
inline constexpr const char* kTinySimulation = R"(particles: {diameter: 400 nm}
gravity: [0, 0, -1e9 m/s^2]
simulate:
  packing: {count: 60, box_min: [0, 0, 0], box_max: [2 um, 2 um, 2 um], seed: 3, speed: 0.5 m/s}
  walls:
    - {name: substrate, normal: [0, 0, 1]}
    - {name: lid, point: [0, 0, 2 um], normal: [0, 0, -1], material: punch,
       velocity: [0, 0, -5 m/s], travel: 0.8 um, reverse: true}
  duration: 0.4 us
  records: 20
)";

// The files a run left in an output directory, without the run lock every run keeps there
// (engine/io/output_dir.hpp).
inline int output_file_count(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir)) return 0;
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    n += e.path().filename() != ".aggfit.lock";
  return n;
}

inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command line: exit code, stdout, stderr (through a file of the test's own).
inline CliRun run_command(const std::string& command, const std::string& prefix) {
  const std::filesystem::path err_file = test_temp(prefix, "stderr.txt");
  const std::string cmd = command + " 2>" + err_file.string();
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_all(err_file);
  return r;
}

#ifdef AGGFIT_BINARY
inline CliRun run_aggfit(const std::string& args, const std::string& prefix = "aggfit_") {
  return run_command(std::string(AGGFIT_BINARY) + " " + args, prefix);
}
#endif

}  // namespace aggfit::testing
