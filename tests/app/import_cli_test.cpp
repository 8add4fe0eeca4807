// aggfit import end to end: real exports and the shipped synthetic set (against its truth
// record), data.h5 and summary.json contents, --exclude, and bad input that leaves earlier
// outputs untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/io/hdf5_file.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSource = AGGFIT_SOURCE_DIR;
const std::string kReal = kSource + "/tests/data/indentation/";
const std::string kSynthetic = kSource + "/data/measured/synthetic-silica-300/";

CliRun aggfit(const std::string& args) { return run_aggfit(args, "aggfit_import_"); }
fs::path temp(const std::string& name) { return test_temp("aggfit_import_", name); }

std::string synthetic_files() {
  std::string s;
  for (int seed = 101; seed <= 105; ++seed)
    s += " " + kSynthetic + "silica300_" + std::to_string(seed) + ".txt";
  return s;
}

TEST(ImportCli, RealExportsGiveDataFileAndSummary) {
  const fs::path out = temp("out");
  const CliRun r = aggfit("import " + kReal + "hysitron_RobinSteel0000LC.txt " + kReal +
                          "hysitron_Exp-50mN_0000.hld " + kReal +
                          "flat_punch_semicolon_comma.csv -o " + out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["files"].size(), 3u);
  for (const auto& f : j["files"])
    for (const char* key :
         {"points", "segments", "contact_point", "h_max", "F_max", "E_el", "E_pl", "flags"})
      EXPECT_TRUE(f.contains(key)) << key;
  EXPECT_EQ(j["files"][0]["points"], 5304);
  EXPECT_EQ(j["files"][1]["segments"].size(), 4u);
  // The .hld's threshold crossing (by hand, tests/data/indentation/README.md) and its power-law
  // contact (decision 65, tests/calibrate/experiment/readers_test.cpp).
  EXPECT_TRUE(IsClose(j["files"][1]["contact_point"]["threshold_depth"], -7.292e-9, 0, 0.001e-9));
  EXPECT_TRUE(IsClose(j["files"][1]["contact_point"]["depth"], -11.366e-9, 0, 0.001e-9));
  EXPECT_EQ(j["files"][1]["contact_point"]["onset"], "power-law");
  EXPECT_TRUE(IsClose(j["files"][2]["E_el"], 1e-12, 1e-6));
  EXPECT_EQ(j, nlohmann::json::parse(read_all(out / "summary.json")));

  Hdf5File h5((out / "data.h5").string(), Hdf5File::Mode::kRead);
  EXPECT_EQ(h5.read_doubles("/grid").size(), 101u);
  EXPECT_EQ(h5.read_doubles("/mean/loading").size(), 101u);
  EXPECT_EQ(h5.read_integers("/mean/loading_count")[50], 3);
  EXPECT_EQ(h5.read_doubles("/curves/hysitron_RobinSteel0000LC/raw/h").size(), 5304u);
  EXPECT_TRUE(
      IsClose(h5.read_double_attribute("/curves/hysitron_Exp-50mN_0000/clean", "contact_depth"),
              -11.366e-9, 0, 0.001e-9));
  EXPECT_EQ(h5.read_string_attribute("/curves/hysitron_Exp-50mN_0000/clean", "contact_onset"),
            "power-law");
  EXPECT_NE(h5.read_string_attribute("/curves/hysitron_Exp-50mN_0000/raw", "metadata")
                .find("Drift Rate: 0.03648 nm/s"),
            std::string::npos);
  EXPECT_EQ(h5.read_string_attribute("/", "normalization"), "per-curve");
  EXPECT_TRUE(fs::exists(out / "config.resolved.yaml"));
}

TEST(ImportCli, ShippedSyntheticSetAgainstItsTruth) {
  const fs::path out = temp("out");
  const CliRun r = aggfit("import" + synthetic_files() + " -o " + out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto truth = nlohmann::json::parse(read_all(kSynthetic + "summary.json"));
  ASSERT_EQ(j["files"].size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    const auto& f = j["files"][k];
    const auto& t = truth["tests"][k];
    SCOPED_TRACE(f["name"].get<std::string>());
    EXPECT_EQ(f["points"], t["points"]);
    // The first nanometres of a contact carry less force than the noise (0.1 µN). The
    // aggregates' onsets are curved (m 1.2-1.3 fitted; 1.8 on the fragmenting 105, whose first
    // touch is one particle's Hertz onset and the next particles' after it): the power law
    // (decision 65) finds 101-104 within 0.5 nm of the truth (the straight line: 1.5-2.1 nm
    // late) and 105 2.3 nm early (the line: 2.8 nm late).
    const double dc = f["contact_point"]["depth"].get<double>() - t["contact_offset"].get<double>();
    EXPECT_EQ(f["contact_point"]["onset"], "power-law");
    EXPECT_LT(std::fabs(dc), k == 4 ? 2.5e-9 : 0.5e-9);
    EXPECT_TRUE(IsClose(f["F_max"], t["F_max"], 0, 1.0e-6));  // noise 0.1 µN, offset removed
    EXPECT_TRUE(IsClose(f["E_el"].get<double>() + f["E_pl"].get<double>(),
                        t["E_el"].get<double>() + t["E_pl"].get<double>(), 0.05));
  }
  // The fragmenting aggregates (104, 105) are flagged, not dropped; --exclude removes them.
  EXPECT_EQ(j["mean"]["curves"], 5);
  ASSERT_GE(j["outliers"].size(), 1u);
  const CliRun ex = aggfit("import" + synthetic_files() + " -o " + out.string() +
                           " --exclude silica300_104 --exclude silica300_105 --json");
  ASSERT_EQ(ex.code, 0) << ex.err;
  const auto je = nlohmann::json::parse(ex.out);
  EXPECT_EQ(je["mean"]["curves"], 3);
  EXPECT_EQ(je["files"][3]["flags"][0], "excluded (--exclude)");
  EXPECT_EQ(je["files"][3]["excluded"], true);
}

TEST(ImportCli, BadInputLeavesEarlierOutputsAlone) {
  const fs::path out = temp("out");
  ASSERT_EQ(aggfit("import " + kReal + "flat_punch_brackets.csv -o " + out.string()).code, 0);
  const std::string before = read_all(out / "data.h5");
  const fs::path bad = temp("broken.csv");
  std::ofstream(bad) << "h [nm],F [uN]\n1,2\n3,x\n";
  const CliRun r =
      aggfit("import " + kReal + "flat_punch_brackets.csv " + bad.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "aggfit: data error: " + bad.string() +
                       ":3: non-numeric value 'x' in column 'F [uN]'\n");
  EXPECT_EQ(read_all(out / "data.h5"), before);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out))
    files += e.is_regular_file() && e.path().filename() != ".aggfit.lock";
  EXPECT_EQ(files, 3u);  // data.h5, config.resolved.yaml, summary.json: nothing staged left

  EXPECT_EQ(aggfit("import " + kReal + "triboscan_results_export.txt -o " + out.string()).code, 3);
  EXPECT_EQ(
      aggfit("import " + kReal + "flat_punch_brackets.csv -o " + out.string() + " --exclude nope")
          .code,
      2);
  const CliRun key = aggfit("import " + kReal + "flat_punch_brackets.csv -o " + out.string() +
                            " --set import.bogus=1");
  EXPECT_EQ(key.code, 2);
  EXPECT_NE(key.err.find("import.bogus"), std::string::npos) << key.err;
  EXPECT_EQ(aggfit("import " + kReal + "flat_punch_brackets.csv " + kReal +
                   "flat_punch_brackets.csv -o " + out.string())
                .code,
            2);
}

}  // namespace
}  // namespace aggfit::testing
