// aggfit calibrate and aggfit report end to end: outputs and their keys, calibrated.yaml
// accepted by aggfit indent, a calibration killed with SIGKILL resuming from its journal to
// the same result, SIGTERM finishing cleanly with the best so far, bad configs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "tests/support/cli.hpp"
#include "tests/support/study.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

CliRun aggfit(const std::string& args) { return run_aggfit(args, "aggfit_calibrate_"); }
fs::path temp(const std::string& name) { return test_temp("aggfit_calibrate_", name); }

// A 60-particle model (0.1 s a candidate) fitted to the shipped synthetic set.
std::string config(const std::string& extra = "") {
  const fs::path p = temp("cal.yaml");
  std::ofstream(p) << "aggregate: {structure: random, particle_count: 60}\n"
                      "indentation: {speed: 0.5 m/s, max_displacement: 50 nm, quasi_static: "
                      "{kinetic_limit: 0, inertial_limit: 0, force_balance: 0}, equilibrate: "
                      "{kinetic_tolerance: 1e-10}}\n"
                      "calibration:\n"
                      "  data: "
                   << AGGFIT_SOURCE_DIR
                   << "/data/measured/synthetic-silica-300\n"
                      "  parameters:\n"
                      "    - {path: bond.strength_factor, lower: 3, upper: 300, scale: log}\n"
                      "    - {path: bond.stiffness_factor, lower: 0.1, upper: 10, scale: log}\n"
                      "  driver: nlopt:LN_SBPLX\n"
                      "  nlopt: {starts: 1}\n"
                      "  profile_points: 3\n"
                      "  fresh_seeds: 1\n"
                   << extra;
  return p.string();
}

// The report is one file: nothing a browser would fetch from elsewhere (src or href with a
// scheme; the SVGs' xmlns are names, not loads), and its tables and plots are closed.
void expect_self_contained(const std::string& html) {
  for (const std::string attr : {"src=", "href="})
    for (std::size_t at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
      const std::string value = html.substr(at + attr.size() + 1, 8);
      EXPECT_EQ(value.find("http"), std::string::npos) << html.substr(at, 80);
      EXPECT_EQ(value.find("//"), std::string::npos) << html.substr(at, 80);
    }
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = html.find(what); at != std::string::npos; at = html.find(what, at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(count("<table"), count("</table>"));
  EXPECT_EQ(count("<svg"), count("</svg>"));
  EXPECT_EQ(count("<html"), 1u);
  EXPECT_EQ(count("</html>"), 1u);
}

// Where Chromium is installed (Debian's chromium): the report renders headless to a PNG with no
// console message (it has no script: any would be an error) and no attempt at the network
// (every host name resolves to nothing, and a failed load would be logged).
void expect_renders_in_chromium(const fs::path& html) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    std::printf("chromium not installed: the report's browser check is skipped\n");
    return;
  }
  const fs::path png = temp("report.png"), log = temp("chromium.log");
  fs::remove(png);
  const std::string cmd =
      "chromium --headless=new --no-sandbox --disable-gpu --hide-scrollbars "
      "--no-first-run --user-data-dir=" +
      temp("chromium-profile").string() +
      " --host-resolver-rules='MAP * ~NOTFOUND' --enable-logging=stderr "
      "--v=0 --window-size=1000,3000 --screenshot=" +
      png.string() + " file://" + fs::absolute(html).string() + " 2>" + log.string() +
      " >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_all(log);
  const std::string image = read_all(png);
  ASSERT_GT(image.size(), 10000u) << "a blank page is a few hundred bytes";
  EXPECT_EQ(image.substr(1, 3), "PNG");
  const std::string messages = read_all(log);
  EXPECT_EQ(messages.find("CONSOLE"), std::string::npos) << messages;
  EXPECT_EQ(messages.find("ERR_NAME_NOT_RESOLVED"), std::string::npos) << messages;
}

TEST(CalibrateCli, OutputsReportAndCalibratedSet) {
  const fs::path out = temp("out");
  const CliRun r = aggfit("calibrate " + config("  max_evaluations: 8\n") + " -o " + out.string() +
                          " --no-progress");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("report: "), std::string::npos) << r.out;
  const auto j = summary(out);
  for (const char* key : {"parameters", "objective", "evaluations", "cache_hits", "wall_seconds",
                          "threads", "termination", "driver", "flags"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* p : {"bond.strength_factor", "bond.stiffness_factor"}) {
    ASSERT_TRUE(j["parameters"].contains(p));
    EXPECT_TRUE(j["parameters"][p].contains("value"));
    EXPECT_TRUE(j["parameters"][p].contains("std_error"));
    EXPECT_EQ(j["parameters"][p]["ci95"].size(), 2u);
  }
  EXPECT_EQ(j["evaluations"], 8);
  const std::string html = read_all(out / "report.html");
  EXPECT_NE(html.find("<h2>Parameters</h2>"), std::string::npos);
  expect_self_contained(html);
  expect_renders_in_chromium(out / "report.html");
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_NE(html.find("<svg"), std::string::npos);
    // The scales of the normalized curves, and the same curves in physical units.
    EXPECT_NE(html.find("h_ref = "), std::string::npos);
    EXPECT_NE(html.find(" nm, F_ref = "), std::string::npos);
    EXPECT_NE(html.find("<h3>In physical units</h3>"), std::string::npos);
    EXPECT_NE(html.find("measured mean (unloading)"), std::string::npos);
    // The optimum on its profiles (3 profile points each), with its interval.
    EXPECT_NE(html.find("Profile through the optimum"), std::string::npos);
    EXPECT_NE(html.find(">optimum<"), std::string::npos);
    // Counts that add up to the journal's 17: the driver's 8 evaluations and the intervals' 2
    // Jacobian steps plotted, 6 profile points (3 per parameter), 1 fresh seed.
    EXPECT_NE(html.find("8 candidates of the driver and 2 Jacobian steps at the optimum plotted, "
                        "of 17 journal entries; 6 profile points; 1 fresh-seed runs"),
              std::string::npos);
  }
  // fit.csv: a provenance line, a header with units, one row per grid point.
  std::istringstream fit(read_all(out / "fit.csv"));
  std::string line;
  std::size_t rows = 0;
  ASSERT_TRUE(std::getline(fit, line));
  EXPECT_EQ(line.rfind("# aggfit ", 0), 0u) << line;
  ASSERT_TRUE(std::getline(fit, line));
  EXPECT_NE(line.find("measured_loading [N]"), std::string::npos) << line;
  while (std::getline(fit, line)) ++rows;
  EXPECT_GT(rows, 10u);
  // The calibrated set runs as it is.
  const CliRun ind = aggfit("indent " + (out / "calibrated.yaml").string() + " -o " +
                            temp("indent").string() + " --no-progress --json");
  ASSERT_EQ(ind.code, 0) << ind.err;
  // aggfit report regenerates the report from the journal.
  fs::remove(out / "report.html");
  ASSERT_EQ(aggfit("report " + out.string()).code, 0);
  EXPECT_TRUE(fs::exists(out / "report.html"));
  const CliRun rep = aggfit("report " + out.string() + " --json");
  ASSERT_EQ(rep.code, 0) << rep.err;
  EXPECT_EQ(nlohmann::json::parse(rep.out)["command"], "report");
}

TEST(CalibrateCli, KilledCalibrationResumesToTheSameResult) {
  const std::string cfg = config("  max_evaluations: 14\n");
  const fs::path whole = temp("whole"), killed = temp("killed");
  fs::remove_all(whole);
  fs::remove_all(killed);
  ASSERT_EQ(aggfit("calibrate " + cfg + " -o " + whole.string() + " --no-progress").code, 0);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string o = killed.string();
    execl(AGGFIT_BINARY, AGGFIT_BINARY, "calibrate", cfg.c_str(), "-o", o.c_str(), "--no-progress",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  wait_for_journal(killed, 5);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::size_t kept = journal_entries(killed);
  ASSERT_GE(kept, 5u);
  EXPECT_FALSE(fs::exists(killed / "summary.json"));
  const CliRun again = aggfit("calibrate " + cfg + " -o " + killed.string() + " --no-progress");
  ASSERT_EQ(again.code, 0) << again.err;
  const auto a = summary(whole), b = summary(killed);
  EXPECT_EQ(b["journal_entries_at_start"], kept);
  EXPECT_EQ(b["simulated"].get<long>() + static_cast<long>(kept), a["simulated"].get<long>());
  EXPECT_EQ(a["parameters"], b["parameters"]);
  EXPECT_EQ(a["objective"], b["objective"]);
}

TEST(CalibrateCli, SigtermFinishesWithTheBestSoFar) {
  const fs::path out = temp("term");
  fs::remove_all(out);
  const std::string cfg = config("  max_evaluations: 400\n");
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string o = out.string();
    execl(AGGFIT_BINARY, AGGFIT_BINARY, "calibrate", cfg.c_str(), "-o", o.c_str(), "--no-progress",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  wait_for_journal(out, 3);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto j = summary(out);
  EXPECT_EQ(j["termination"], "stopped by signal: best so far");
  EXPECT_LT(j["evaluations"].get<int>(), 400);
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_TRUE(fs::exists(out / "calibrated.yaml"));
}

TEST(CalibrateCli, ASecondSignalAbandonsTheRunningIndentations) {
  // The first SIGTERM lets the running indentations finish (minutes each here: the punch at
  // 1e-3 of its speed) and says how to stop sooner; the second abandons them. Nothing had
  // finished, so there is no result and no journal (a calibration keeps its target.h5). The
  // same for a sweep.
  const std::string cfg = config(
      "sweep:\n  parameters:\n    - {path: bond.strength_factor, values: \"10, 100\", "
      "reference: 1000}\n");
  for (const std::string command : {"calibrate", "sweep"}) {
    SCOPED_TRACE(command);
    const fs::path out = temp("abandon_" + command), err = temp("abandon_" + command + ".err");
    fs::remove_all(out);
    fs::remove(err);
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string line = "exec " + std::string(AGGFIT_BINARY) + " " + command + " " + cfg +
                               " -o " + out.string() +
                               " --no-progress --set indentation.speed=0.0005m/s 2>" + err.string();
      execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // The signal handlers are installed just after target.h5 (calibrate) or the design's line
    // on stderr (sweep).
    auto started = [&] {
      return command == "calibrate" ? fs::exists(out / "target.h5")
                                    : read_all(err).find("design") != std::string::npos;
    };
    for (int k = 0; k < 1200 && !started(); ++k) usleep(50000);
    usleep(500000);
    kill(pid, SIGTERM);
    usleep(1000000);
    int status = 0;
    EXPECT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the first signal waits for the running runs";
    kill(pid, SIGTERM);
    pid_t done = 0;
    for (int k = 0; k < 1200 && done == 0; ++k)
      if ((done = waitpid(pid, &status, WNOHANG)) == 0) usleep(50000);
    if (done == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      FAIL() << "the running indentations were not abandoned within 60 s";
    }
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const std::string message = read_all(err);
    EXPECT_NE(message.find("signal again to abandon them"), std::string::npos) << message;
    EXPECT_NE(message.find("abandoning the running indentations"), std::string::npos) << message;
    EXPECT_NE(message.find("aggfit " + command + ": stopped before any"), std::string::npos)
        << message;
    EXPECT_FALSE(fs::exists(out / "journal.h5"));
    EXPECT_FALSE(fs::exists(out / "summary.json"));
  }
}

TEST(CalibrateCli, AnotherStudysJournalIsNotOverwritten) {
  const fs::path out = temp("other");
  fs::remove_all(out);
  ASSERT_EQ(aggfit("calibrate " + config("  max_evaluations: 3\n") + " -o " + out.string() +
                   " --no-progress --set calibration.profile_points=0")
                .code,
            0);
  const std::string before = read_all(out / "journal.h5");
  const CliRun r = aggfit("calibrate " + config("  max_evaluations: 3\n") + " -o " + out.string() +
                          " --no-progress --set bond.radius=10nm");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("belongs to another study"), std::string::npos) << r.err;
  EXPECT_EQ(read_all(out / "journal.h5"), before);
}

TEST(CalibrateCli, BadConfigNamesTheKey) {
  const CliRun r =
      aggfit("calibrate " + config("  max_evaluations: 8\n") + " -o " + temp("bad").string() +
             " --set calibration.parameters.0.path=bond.strenght");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("calibration.parameters.0.path"), std::string::npos) << r.err;
  const CliRun d = aggfit("calibrate " + config("  max_evaluations: 8\n") + " -o " +
                          temp("bad").string() + " --set calibration.data=/nonexistent");
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("calibration.data"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace aggfit::testing
