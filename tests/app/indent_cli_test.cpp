// aggfit generate and aggfit indent end to end: files, summary keys, XDMF, an aggregate loaded
// back from aggregate.h5 and from a text table, bad input, and a killed run that leaves a
// readable partial HDF5 file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / ("aggfit_indent_" + std::string(info->name()));
  fs::create_directories(dir);
  return dir / name;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The value of XML attribute `name` in `tag` ("" when absent).
std::string xml_attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

// What ParaView and meshio do with run*.xdmf: every DataItem is read, an HDF one from run.h5 by
// its path, an XML one from its text, and must hold exactly Dimensions numbers; every topology
// has its connectivity (a Polyvertex without one has no cells: issue 20).
void expect_readable_xdmf(const fs::path& run, const Hdf5File& h5) {
  std::size_t hdf = 0, inline_items = 0, topologies = 0;
  for (const char* name : {"run.xdmf", "run-bonds.xdmf", "run-walls.xdmf"}) {
    const std::string x = file_text(run / name);
    ASSERT_NE(x.find("<Xdmf Version=\"3.0\">"), std::string::npos) << name;
    EXPECT_NE(x.find("CollectionType=\"Temporal\""), std::string::npos) << name;
    for (std::size_t at = x.find("<DataItem"); at != std::string::npos;
         at = x.find("<DataItem", at + 1)) {
      const std::size_t open_end = x.find('>', at), close = x.find("</DataItem>", at);
      const std::string tag = x.substr(at, open_end - at),
                        body = x.substr(open_end + 1, close - open_end - 1);
      std::istringstream dims(xml_attribute(tag, "Dimensions"));
      std::size_t expected = 1, d = 0;
      while (dims >> d) expected *= d;
      if (xml_attribute(tag, "Format") == "HDF") {
        ASSERT_EQ(body.rfind("run.h5:", 0), 0u) << body;
        const std::string path = body.substr(7);
        ASSERT_TRUE(h5.exists(path)) << name << ": " << path;
        const std::size_t got = xml_attribute(tag, "NumberType") == "Int"
                                    ? h5.read_integers(path).size()
                                    : h5.read_doubles(path).size();
        EXPECT_EQ(got, expected) << name << ": " << path;
        ++hdf;
      } else {
        ASSERT_EQ(xml_attribute(tag, "Format"), "XML") << tag;
        std::istringstream numbers(body);
        std::size_t count = 0;
        for (double v = 0; numbers >> v;) ++count;
        EXPECT_EQ(count, expected) << name << ": " << body;
        ++inline_items;
      }
    }
    for (std::size_t at = x.find("<Topology"); at != std::string::npos;
         at = x.find("<Topology", at + 1)) {
      EXPECT_EQ(x.find("<DataItem", at), x.find('>', at) + 1) << name << ": no connectivity";
      ++topologies;
    }
  }
  EXPECT_GT(hdf, 40u);
  EXPECT_EQ(inline_items, 9u) << "three snapshots of two squares: cells, corners, wall index";
  EXPECT_EQ(topologies, 9u) << "particles, bonds and walls at three snapshots";
  const std::string particles = file_text(run / "run.xdmf");
  EXPECT_NE(particles.find("Name=\"stress\" AttributeType=\"Tensor\""), std::string::npos);
  EXPECT_NE(file_text(run / "run-bonds.xdmf").find("Polyline"), std::string::npos);
  EXPECT_NE(file_text(run / "run-walls.xdmf").find("Quadrilateral"), std::string::npos);
}

// run.csv: a provenance comment, a header with every column's unit, then /series row by row.
void expect_run_csv(const fs::path& run, const Hdf5File& h5) {
  std::istringstream csv(file_text(run / "run.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line.rfind("# aggfit ", 0), 0u) << line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line.rfind("time [s],h [m],punch_force [N],", 0), 0u) << line;
  const std::vector<double> h = h5.read_doubles("/series/h"),
                            f = h5.read_doubles("/series/punch_force");
  std::size_t rows = 0;
  for (; std::getline(csv, line); ++rows) {
    if (rows >= h.size()) break;
    std::istringstream fields(line);
    std::string time, depth, force;
    std::getline(fields, time, ',');
    std::getline(fields, depth, ',');
    std::getline(fields, force, ',');
    EXPECT_EQ(std::stod(depth), h[rows]) << "17 digits: the same double";
    EXPECT_EQ(std::stod(force), f[rows]);
  }
  EXPECT_EQ(rows, h.size());
}

int aggfit(const std::string& args, std::string* err = nullptr) {
  const fs::path err_file = temp("stderr.txt");
  const std::string cmd =
      std::string(AGGFIT_BINARY) + " " + args + " >/dev/null 2>" + err_file.string();
  const int status = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(err_file);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string config_file(const std::string& text) {
  const fs::path p = temp("config.yaml");
  std::ofstream(p) << text;
  return p.string();
}

const char* kSmall = R"(aggregate: {structure: fcc, particle_count: 150}
indentation: {max_displacement: 40 nm, snapshots: [{at: 0.5}]}
bond: {strength_factor: 100}
)";

nlohmann::json summary_named(const fs::path& dir, const std::string& name) {
  std::ifstream in(dir / name);
  return nlohmann::json::parse(in);
}
nlohmann::json summary(const fs::path& dir) { return summary_named(dir, "summary.json"); }

TEST(IndentCli, SpeedStudyHalvesSpeedAndKineticLimitPerLocalDamping) {
  // MODEL.md §6a: each level halves the speed and the kinetic limit; one series per alpha
  // (hold_damping -1: the alpha studied applies during holds too, so alpha = 0 is no local
  // damping at all).
  const std::string cfg = config_file(
      "aggregate: {structure: random, particle_count: 60}\n"
      "bond: {strength_factor: 3}\n"
      "indentation: {speed: 0.5 m/s, max_displacement: 30 nm, quasi_static: {hold_damping: -1}}\n");
  const fs::path out = temp("study");
  ASSERT_EQ(aggfit("indent " + cfg + " --speed-study --speed-levels 2 --local-damping 0,0.3 -o " +
                   out.string()),
            0);
  const nlohmann::json j = summary_named(out, "speed_study.json");
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["runs"][0]["local_damping"], 0.0);
  EXPECT_EQ(j["runs"][2]["local_damping"], 0.3);
  EXPECT_EQ(j["runs"][1]["speed"].get<double>(), 0.5 * j["runs"][0]["speed"].get<double>());
  EXPECT_EQ(j["runs"][1]["kinetic_limit"].get<double>(),
            0.5 * j["runs"][0]["kinetic_limit"].get<double>());
  for (int k : {0, 2}) {
    ASSERT_EQ(j["runs"][k]["status"], "ok");
    EXPECT_TRUE(j["runs"][k]["max_curve_difference_to_slower"].is_number());
    EXPECT_TRUE(j["runs"][k].contains("unrelaxed_holds"));
  }
  EXPECT_TRUE(j["runs"][1]["max_curve_difference_to_slower"].is_null()) << "the slowest";
  EXPECT_EQ(j["runs"][0]["local_damping_share_of_work"], 0.0);
  EXPECT_GT(j["runs"][2]["local_damping_share_of_work"].get<double>(), 0.0);
}

TEST(IndentCli, SpeedStudyReplicasCompareDistributions) {
  // --replicas 2: each speed twice, the second with Nsf x (1 + 1e-12); per speed the mean and
  // sd of the replicas, and against the slower speed the mean-curve difference and what of it
  // exceeds two standard errors (decision 49). Replica 0 is the plain run.
  const std::string cfg = config_file(
      "aggregate: {structure: random, particle_count: 60}\n"
      "bond: {strength_factor: 3}\n"
      "indentation: {speed: 0.5 m/s, max_displacement: 30 nm}\n");
  const fs::path plain = temp("plain"), twice = temp("twice");
  ASSERT_EQ(aggfit("indent " + cfg + " --speed-study --speed-levels 2 -o " + plain.string()), 0);
  ASSERT_EQ(
      aggfit("indent " + cfg + " --speed-study --speed-levels 2 --replicas 2 -o " + twice.string()),
      0);
  const nlohmann::json p = summary_named(plain, "speed_study.json");
  const nlohmann::json j = summary_named(twice, "speed_study.json");
  EXPECT_EQ(j["replicas"], 2);
  ASSERT_EQ(j["runs"].size(), 4u);
  ASSERT_EQ(j["speeds"].size(), 2u);
  EXPECT_EQ(j["runs"][1]["replica"], 1);
  EXPECT_EQ(j["runs"][2]["speed"], p["runs"][1]["speed"]);
  // Replica 0 of each speed is the run without replicas, bit for bit.
  EXPECT_EQ(j["runs"][0]["F_max"], p["runs"][0]["F_max"]);
  EXPECT_EQ(j["runs"][2]["F_max"], p["runs"][1]["F_max"]);
  const nlohmann::json& fast = j["speeds"][0];
  EXPECT_EQ(fast["replicas"], 2);
  const double f0 = j["runs"][0]["F_max"], f1 = j["runs"][1]["F_max"];
  EXPECT_DOUBLE_EQ(fast["F_max"]["mean"].get<double>(), 0.5 * (f0 + f1));
  EXPECT_NEAR(fast["F_max"]["sd"].get<double>(), std::fabs(f0 - f1) / std::sqrt(2.0), 1e-12 * f0);
  ASSERT_TRUE(fast.contains("to_slower"));
  EXPECT_LE(fast["to_slower"]["curve_difference_beyond_two_se"].get<double>(),
            fast["to_slower"]["mean_curve_difference"].get<double>());
  EXPECT_FALSE(j["speeds"][1].contains("to_slower")) << "the slowest";
  // Without replicas the speeds are the single runs, and the criterion the plain one.
  ASSERT_EQ(p["speeds"].size(), 2u);
  EXPECT_EQ(p["speeds"][0]["F_max"]["sd"], 0.0);
  EXPECT_EQ(p["speeds"][0]["to_slower"]["mean_curve_difference"],
            p["runs"][0]["max_curve_difference_to_slower"]);
}

TEST(IndentCli, GenerateThenIndentTheSavedAggregate) {
  const std::string cfg = config_file(kSmall);
  const fs::path gen = temp("gen"), run = temp("run");
  ASSERT_EQ(aggfit("generate " + cfg + " -o " + gen.string()), 0);
  const nlohmann::json g = summary(gen);
  for (const char* key : {"particle_count", "diameter", "porosity", "coordination_number",
                          "bond_count", "seed", "wall_seconds"})
    EXPECT_TRUE(g.contains(key)) << key;
  EXPECT_EQ(g["particle_count"], 150);
  ASSERT_EQ(aggfit("indent " + cfg + " --aggregate " + (gen / "aggregate.h5").string() + " -o " +
                   run.string()),
            0);
  const nlohmann::json j = summary(run);
  for (const char* key : {"F_max",
                          "E_el",
                          "E_pl",
                          "E_tot",
                          "Ep_over_Eel",
                          "breakage_force",
                          "breakage_relative_displacement",
                          "intact_bond_fraction",
                          "bond_count_initial",
                          "broken_bonds_tension",
                          "broken_bonds_shear",
                          "steps",
                          "time_step",
                          "wall_seconds",
                          "particle_steps_per_second",
                          "kinetic_to_work_ratio_max",
                          "dissipation",
                          "energy_balance_error",
                          "rumpf",
                          "fragments"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["breakage_force"].is_null()) << "strong bonds: no breakage";
  // Strong bonds: the pieces of the start, none of them moved aside.
  EXPECT_GE(j["fragments"]["count"].get<int>(), 1);
  EXPECT_EQ(j["fragments"]["count"], j["fragments"]["initial_count"]);
  EXPECT_EQ(j["fragments"]["mass_share_moved_over_0.1_diameter"].get<double>(), 0.0);
  EXPECT_LT(j["energy_balance_error"].get<double>(), 0.01);
  EXPECT_EQ(j["bond_count_initial"], g["bond_count"]);
  Hdf5File h5((run / "run.h5").string(), Hdf5File::Mode::kRead);
  EXPECT_GT(h5.read_doubles("/series/punch_force").size(), 10u);
  EXPECT_EQ(h5.read_doubles("/series/hold").size(), h5.read_doubles("/series/h").size());
  // "No breakage" is NaN in every file (JSON: null above), docs/file-formats.md.
  EXPECT_TRUE(std::isnan(h5.read_double_attribute("/analysis", "breakage_force")));
  for (const char* key : {"quasi_static", "equilibration"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["equilibration"]["converged"].get<bool>());
  EXPECT_TRUE(h5.exists("/snapshots/2/position")) << "h=0.5, max and end";
  EXPECT_TRUE(h5.exists("/analysis/layers/0/force"));
  EXPECT_EQ(h5.read_doubles("/analysis/fragments/mass_share").size(),
            j["fragments"]["count"].get<std::size_t>());
  expect_readable_xdmf(run, h5);
  expect_run_csv(run, h5);
  // Provenance: the hash of config.resolved.yaml, loaded again, is the one every file records.
  const std::string hash =
      Config::from_file((run / "config.resolved.yaml").string(), aggfit_schema()).hash();
  EXPECT_EQ(hash.size(), 16u);
  EXPECT_EQ(j["config_hash"], hash);
  EXPECT_EQ(h5.read_string_attribute("/", "config_hash"), hash);
  EXPECT_EQ(summary(gen)["config_hash"], hash) << "generate ran the same config";
  EXPECT_FALSE(fs::exists(run / "run.partial.h5")) << "removed once complete";
}

TEST(IndentCli, TextTableAggregateAndBadInput) {
  const std::string cfg = config_file(kSmall);
  const fs::path table = temp("spheres.txt");
  std::ofstream(table) << "x [nm] y [nm] z [nm] radius [nm]\n0 0 200 200\n0 0 600 200\n";
  EXPECT_EQ(
      aggfit("indent " + cfg + " --aggregate " + table.string() + " -o " + temp("two").string()),
      0);
  std::ofstream(table) << "x [nm] y [nm] z [nm] radius [nm]\n0 0 200\n";
  std::string err;
  EXPECT_EQ(
      aggfit("indent " + cfg + " --aggregate " + table.string() + " -o " + temp("bad").string(),
             &err),
      3);
  EXPECT_NE(err.find("spheres.txt"), std::string::npos) << err;
  EXPECT_EQ(
      aggfit("indent " + cfg + " --set indentation.speed=-1 -o " + temp("neg").string(), &err), 2);
  EXPECT_NE(err.find("indentation.speed"), std::string::npos) << err;
}

TEST(IndentCli, AKilledRunLeavesAReadablePartialFile) {
  // A slow run (tiny speed): killed with SIGKILL once run.partial.h5 exists, the partial file
  // opens and holds the series so far, and no run.h5 appears.
  const std::string cfg = config_file(R"(aggregate: {structure: fcc, particle_count: 150}
indentation: {max_displacement: 40 nm, speed: 0.002, ramp: 0 nm, record_interval: 0.01 nm}
bond: {strength_factor: 100}
)");
  const fs::path dir = temp("killed");
  fs::remove_all(dir);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string out = dir.string();
    execl(AGGFIT_BINARY, AGGFIT_BINARY, "indent", cfg.c_str(), "-o", out.c_str(), "--no-progress",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path partial = dir / "run.partial.h5";
  // Until a partial file with samples exists (the first may come before the first sample on a
  // slow, sanitized build): at most a minute.
  auto samples = [&]() -> std::size_t {
    if (!fs::exists(partial)) return 0;
    try {
      return Hdf5File(partial.string(), Hdf5File::Mode::kRead).read_doubles("/series/h").size();
    } catch (const std::exception&) {
      return 0;
    }
  };
  for (int k = 0; k < 600 && samples() < 2; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(partial));
  Hdf5File h5(partial.string(), Hdf5File::Mode::kRead);
  EXPECT_GT(h5.read_doubles("/series/h").size(), 1u);
  EXPECT_FALSE(fs::exists(dir / "run.h5"));
}

}  // namespace
}  // namespace aggfit::testing
