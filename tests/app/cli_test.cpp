// The aggfit command as a user meets it: exit codes, one-line errors naming the key, complete
// outputs or none, --json, --set, and bitwise-identical results at 1 and 2 threads.
#include "tests/support/cli.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"
#include "engine/core/version.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

// Per-test temporary paths (ctest runs tests in parallel processes) and the binary, as in
// tests/support/cli.hpp.
fs::path temp(const std::string& name) { return test_temp("aggfit_cli_", name); }
CliRun aggfit(const std::string& args) { return run_aggfit(args, "aggfit_cli_"); }

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = temp(name);
  std::ofstream(p) << text;
  return p.string();
}

const char* kTiny = kTinySimulation;

int count_files(const fs::path& dir) { return output_file_count(dir); }

TEST(Cli, HelpAndVersion) {
  const CliRun help = aggfit("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("simulate"), std::string::npos);
  const CliRun version = aggfit("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out.rfind("aggfit ", 0), 0u) << version.out;
  // The version every output records, with the commit the binary was built from (refreshed at
  // every build by cmake/version.cmake, not frozen at the last configure).
  EXPECT_EQ(version.out, std::string("aggfit ") + aggfit::version() + "\n");
  if (fs::exists(AGGFIT_SOURCE_DIR "/.git")) {
    EXPECT_NE(version.out.find("(git "), std::string::npos) << version.out;
  }
}

TEST(Cli, SimulateWritesSummaryResolvedConfigAndHdf5) {
  const std::string cfg = write("tiny.yaml", kTiny);
  const fs::path dir = temp("out_ok");
  fs::remove_all(dir);
  const CliRun r = aggfit("simulate " + cfg + " -o " + dir.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_files(dir), 3);
  const auto summary = nlohmann::json::parse(r.out);
  std::ifstream in(dir / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(in), summary) << "--json prints the file's content";
  for (const char* key : {"particle_count", "steps", "time_step", "time_step_source",
                          "wall_seconds", "particle_steps_per_second"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["particle_count"], 60);
  EXPECT_EQ(summary["time_step_source"], "rayleigh");
  EXPECT_GT(summary["steps"].get<int>(), 1000);
  // The resolved config reloads to the same settings.
  const Config resolved =
      Config::from_file((dir / "config.resolved.yaml").string(), aggfit_schema());
  EXPECT_EQ(resolved.integer("simulate.packing.count"), 60);
  EXPECT_EQ(resolved.list_size("simulate.walls"), 2u);
  Hdf5File h5((dir / "simulate.h5").string(), Hdf5File::Mode::kRead);
  EXPECT_EQ(h5.read_doubles("/particles/radius").size(), 60u);
  EXPECT_GE(h5.read_doubles("/series/time").size(), 20u);
}

TEST(Cli, SetOverridesAndTimeStepFromConfig) {
  const std::string cfg = write("tiny.yaml", kTiny);
  const fs::path dir = temp("out_set");
  const CliRun r = aggfit("simulate " + cfg + " -o " + dir.string() +
                          " --json --set time.step=1e-11 --set 'simulate.duration=0.05 us'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["time_step"], 1e-11);
  EXPECT_EQ(s["time_step_source"], "user");
  EXPECT_EQ(s["steps"], 5000);
}

TEST(Cli, ConfigErrorsExitTwoWithOneLineNamingTheKey) {
  const fs::path dir = temp("out_cfgerr");
  fs::remove_all(dir);
  const std::string cfg = write("unknown.yaml", "material:\n  sheer_modulus: 3e10\n");
  CliRun r = aggfit("simulate " + cfg + " -o " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "aggfit: config error: " + cfg +
                       ":2: material.sheer_modulus: unknown key (did you mean 'shear_modulus'?)\n");
  EXPECT_FALSE(fs::exists(dir)) << "nothing written for a bad config";

  r = aggfit("simulate " + write("tiny.yaml", kTiny) + " -o " + dir.string() +
             " --set material.poisson_ratio=0.9");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("material.poisson_ratio: 0.9: must be in [0, 0.5)"), std::string::npos)
      << r.err;

  r = aggfit("simulate /nonexistent.yaml -o " + dir.string());
  EXPECT_EQ(r.code, 2) << "missing config file is a usage error";
  r = aggfit("simulate");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, MalformedParticleTableExitsThreeNamingFileAndLine) {
  const std::string table = write("table.txt", "x [nm] y [nm] z [nm] r [nm]\n0 0 300 200\n1 2\n");
  const std::string cfg =
      write("table.yaml", "simulate:\n  source: table\n  table: " + table + "\n");
  const CliRun r = aggfit("simulate " + cfg + " -o " + temp("out_table").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "aggfit: data error: " + table + ":3: expected 4 values, found 2\n");
}

TEST(Cli, DivergedRunExitsFourAndLeavesEarlierOutputsIntact) {
  const std::string cfg = write("tiny.yaml", kTiny);
  const fs::path dir = temp("out_diverge");
  fs::remove_all(dir);
  ASSERT_EQ(aggfit("simulate " + cfg + " -o " + dir.string()).code, 0);
  std::ifstream before_in(dir / "summary.json");
  const auto before = nlohmann::json::parse(before_in);
  // A time step 100x the Rayleigh limit makes the contacts blow up.
  const CliRun r = aggfit("simulate " + cfg + " -o " + dir.string() + " --set time.step=2e-9");
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(r.err.rfind("aggfit: simulation failed: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line";
  EXPECT_EQ(count_files(dir), 3) << "no partial files added";
  std::ifstream after_in(dir / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(after_in), before) << "earlier result untouched";
}

TEST(Cli, BondedLatticeBallReportsAndWritesItsBonds) {
  const fs::path dir = temp("out");
  const CliRun r =
      aggfit("simulate " + std::string(AGGFIT_SOURCE_DIR) + "/configs/bonded-ball.yaml -o " +
             dir.string() + " --json --set 'simulate.duration=0.9 us'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["particle_count"], 141);
  EXPECT_EQ(s["bond_count"], 624) << "every nearest-neighbor pair of the FCC ball";
  const int broken =
      s["broken_bonds"]["tension"].get<int>() + s["broken_bonds"]["shear"].get<int>();
  EXPECT_GT(broken, 0) << "the punch breaks bonds";
  EXPECT_EQ(s["intact_bonds"].get<int>() + broken, 624);
  Hdf5File h5((dir / "simulate.h5").string(), Hdf5File::Mode::kRead);
  const auto intact = h5.read_integers("/bonds/intact");
  const auto step = h5.read_integers("/bonds/broken_step");
  ASSERT_EQ(intact.size(), 624u);
  for (std::size_t b = 0; b < intact.size(); ++b)
    EXPECT_EQ(intact[b] == 1, step[b] == -1) << "broken bonds keep their breaking step";
}

TEST(Cli, BitwiseSameResultAtOneAndTwoThreads) {
  const std::string cfg = write("tiny.yaml", kTiny);
  std::vector<double> x[2];
  for (int t = 1; t <= 2; ++t) {
    const fs::path dir = temp("out_threads" + std::to_string(t));
    ASSERT_EQ(
        aggfit("simulate " + cfg + " -o " + dir.string() + " --threads " + std::to_string(t)).code,
        0);
    Hdf5File h5((dir / "simulate.h5").string(), Hdf5File::Mode::kRead);
    x[t - 1] = h5.read_doubles("/particles/position");
    const auto w = h5.read_doubles("/series/wall_force");
    x[t - 1].insert(x[t - 1].end(), w.begin(), w.end());
  }
  ASSERT_FALSE(x[0].empty());
  EXPECT_EQ(0, std::memcmp(x[0].data(), x[1].data(), x[0].size() * sizeof(double)));
  EXPECT_EQ(x[0].size(), x[1].size());
}

}  // namespace
}  // namespace aggfit::testing
