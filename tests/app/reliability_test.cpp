// The output side of docs/testing.md's reliability table: every command on a full disk, and two
// runs into one directory.
//
// A full disk is injected with the file-size limit (ulimit -f, SIGXFSZ ignored): every write
// past the limit fails with EFBIG exactly where a full file system fails with ENOSPC. Each
// command first runs into its directory unlimited; then a run with other inputs into the same
// directory on the "full disk" must exit 5 with one line naming the file, leave every earlier
// file byte for byte as it was and nothing of its own; then, unlimited again, it completes,
// and a study (calibrate, sweep) ends where an uninterrupted run of the same inputs ends.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "calibrate/core/journal.hpp"
#include "engine/core/checked.hpp"
#include "engine/io/hdf5_file.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return test_temp("aggfit_reliability_", name); }
CliRun aggfit(const std::string& args) { return run_aggfit(args, "aggfit_reliability_"); }

// The same command line with every file limited to `blocks` x 512 bytes (dash's unit).
CliRun aggfit_on_full_disk(const std::string& args, int blocks = 16) {
  return run_command("ulimit -f " + std::to_string(blocks) + "; trap '' XFSZ; exec " +
                         std::string(AGGFIT_BINARY) + " " + args,
                     "aggfit_reliability_");
}

std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".aggfit.lock") m[e.path().filename().string()] = read_all(e.path());
  return m;
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = temp(name);
  std::ofstream(p) << text;
  return p.string();
}

// 60-particle models: about 0.1 s an indentation.
const char* kModel =
    "aggregate: {structure: random, particle_count: 60}\n"
    "indentation: {speed: 0.5 m/s, max_displacement: 50 nm, quasi_static: {kinetic_limit: 0, "
    "inertial_limit: 0, force_balance: 0}, equilibrate: {kinetic_tolerance: 1e-10}}\n";

std::string calibration_config() {
  return write("cal.yaml", std::string(kModel) + "calibration:\n  data: " + AGGFIT_SOURCE_DIR +
                               "/data/measured/synthetic-silica-300\n"
                               "  parameters:\n"
                               "    - {path: bond.strength_factor, lower: 3, upper: 300, "
                               "scale: log}\n"
                               "    - {path: bond.stiffness_factor, lower: 0.1, upper: 10, "
                               "scale: log}\n"
                               "  driver: nlopt:LN_SBPLX\n"
                               "  nlopt: {starts: 1}\n"
                               "  profile_points: 0\n"
                               "  fresh_seeds: 0\n");
}

struct Case {
  std::string name;
  std::string first;   // arguments of the good run, before -o
  std::string second;  // other inputs, run on the full disk and then again unlimited
};

// The one line of an output error, naming a file in the directory: the last line, the only
// error (a study announces its design on the line before).
void expect_output_error(const CliRun& r, const fs::path& dir) {
  EXPECT_EQ(r.code, 5) << r.err;
  const std::size_t at = r.err.find("aggfit: output error: " + dir.string() + "/");
  ASSERT_NE(at, std::string::npos) << r.err;
  EXPECT_TRUE(at == 0 || r.err[at - 1] == '\n') << r.err;
  EXPECT_EQ(r.err.find('\n', at), r.err.size() - 1) << r.err;
  EXPECT_EQ(r.err.find("error"), r.err.find("error", at)) << "one error line: " << r.err;
}

TEST(Reliability, EveryCommandOnAFullDiskKeepsTheEarlierResultsAndLeavesNothing) {
  const std::string tiny = write("tiny.yaml", kTinySimulation);
  const std::string model = write("model.yaml", kModel);
  const std::string synth = write("synth.yaml", std::string(kModel) +
                                                    "synthetic: {curves: 2, first_seed: 5, "
                                                    "name: s, sample_interval: 0.05 s}\n");
  const std::string real = std::string(AGGFIT_SOURCE_DIR) + "/tests/data/indentation/";
  const std::vector<Case> cases = {
      {"simulate", "simulate " + tiny, "simulate " + tiny + " --set simulate.records=30"},
      {"generate", "generate " + model, "generate " + model + " --set aggregate.seed=2"},
      {"indent", "indent " + model, "indent " + model + " --set bond.strength_factor=3"},
      {"import", "import " + real + "flat_punch_brackets.csv",
       "import " + real + "flat_punch_brackets.csv " + real + "flat_punch_semicolon_comma.csv"},
      {"synthesize", "synthesize " + synth,
       "synthesize " + synth + " --set synthetic.noise_seed=9"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = temp(c.name);
    const std::string o = " -o " + dir.string() + " --no-progress";
    const std::string oi = " -o " + dir.string();  // import has no progress to silence
    const std::string tail = c.name == "import" ? oi : o;
    ASSERT_EQ(aggfit(c.first + tail).code, 0);
    const auto before = files_of(dir);
    expect_output_error(aggfit_on_full_disk(c.second + tail), dir);
    EXPECT_EQ(files_of(dir), before) << "earlier results intact, nothing left behind";
    const CliRun again = aggfit(c.second + tail);
    EXPECT_EQ(again.code, 0) << again.err;
    EXPECT_NE(files_of(dir), before);
  }
}

TEST(Reliability, AStudyOnAFullDiskKeepsItsJournalReadableAndResumesToTheSameResult) {
  const std::string cal = calibration_config();
  const fs::path dir = temp("calibrate"), whole = temp("calibrate_whole");
  const fs::path fresh = temp("calibrate_fresh");
  const std::string six = " --no-progress --set calibration.max_evaluations=6";
  ASSERT_EQ(aggfit("calibrate " + cal + " -o " + whole.string() + six).code, 0);
  ASSERT_EQ(aggfit("calibrate " + cal + " -o " + dir.string() +
                   " --no-progress --set calibration.max_evaluations=3")
                .code,
            0);
  const auto before = files_of(dir);
  // Three more candidates into a finished directory: the first one's journal write fails.
  expect_output_error(aggfit_on_full_disk("calibrate " + cal + " -o " + fresh.string() + six, 4),
                      fresh);
  expect_output_error(aggfit_on_full_disk("calibrate " + cal + " -o " + dir.string() + six), dir);
  EXPECT_EQ(files_of(dir), before);
  // aggfit report on the full disk: report.html stays the earlier one.
  expect_output_error(aggfit_on_full_disk("report " + dir.string(), 4), dir);
  EXPECT_EQ(files_of(dir), before);
  // The disk fills in the middle of a new study: the journal holds what finished before and
  // reads; unlimited, the study resumes and ends bit for bit where the uninterrupted one ends.
  const auto journal_size = fs::file_size(whole / "journal.h5");
  const int blocks = static_cast<int>(journal_size / 512 / 2);
  fs::remove_all(fresh);
  expect_output_error(
      aggfit_on_full_disk("calibrate " + cal + " -o " + fresh.string() + six, std::max(blocks, 48)),
      fresh);
  EXPECT_FALSE(fs::exists(fresh / "summary.json"));
  if (fs::exists(fresh / "journal.h5")) {
    std::vector<std::string> paths;
    EXPECT_LE(Journal::read((fresh / "journal.h5").string(), &paths).size(), 6u);
  }
  ASSERT_EQ(aggfit("calibrate " + cal + " -o " + fresh.string() + six).code, 0);
  EXPECT_EQ(read_all(fresh / "summary.json").size() > 0, true);
  const auto a = nlohmann::json::parse(read_all(fresh / "summary.json"));
  const auto b = nlohmann::json::parse(read_all(whole / "summary.json"));
  EXPECT_EQ(a["objective"], b["objective"]);
  EXPECT_EQ(a["parameters"], b["parameters"]);
  EXPECT_EQ(b["resumed"], 0) << "a study into an empty directory resumes nothing";
  EXPECT_GE(a["resumed"].get<int>(), 0);

  const std::string sweep =
      write("sweep.yaml", std::string(kModel) +
                              "sweep:\n  design: sobol-sequence\n  samples: 3\n  parameters:\n"
                              "    - {path: bond.strength_factor, lower: 2, upper: 50}\n");
  const fs::path sdir = temp("sweep"), swhole = temp("sweep_whole");
  ASSERT_EQ(aggfit("sweep " + sweep + " -o " + sdir.string() + " --no-progress").code, 0);
  const auto sbefore = files_of(sdir);
  const std::string six_runs = " --no-progress --set sweep.samples=6";
  expect_output_error(aggfit_on_full_disk("sweep " + sweep + " -o " + sdir.string() + six_runs),
                      sdir);
  EXPECT_EQ(files_of(sdir), sbefore);
  ASSERT_EQ(aggfit("sweep " + sweep + " -o " + sdir.string() + six_runs).code, 0);
  ASSERT_EQ(aggfit("sweep " + sweep + " -o " + swhole.string() + six_runs).code, 0);
  Hdf5File fa((sdir / "sweep.h5").string(), Hdf5File::Mode::kRead);
  Hdf5File fb((swhole / "sweep.h5").string(), Hdf5File::Mode::kRead);
  EXPECT_TRUE(BitwiseEqual(fa.read_doubles("/outputs"), fb.read_doubles("/outputs")));
}

// Every leaf of a JSON document replaced by `leaf` (arrays keep their length).
nlohmann::ordered_json with_leaves(const nlohmann::ordered_json& j,
                                   const nlohmann::ordered_json& leaf) {
  if (j.is_object()) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    for (const auto& [k, v] : j.items()) o[k] = with_leaves(v, leaf);
    return o;
  }
  if (j.is_array()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& v : j) a.push_back(with_leaves(v, leaf));
    return a;
  }
  return leaf;
}

TEST(Reliability, TheReportReadsWhateverSummaryItFinds) {
  // summary.json as a calibration writes it when it cannot estimate (null), and as an editor
  // or another version may leave it: the report is still built from the journal.
  const std::string cal = calibration_config();
  const fs::path dir = temp("report");
  ASSERT_EQ(aggfit("calibrate " + cal + " -o " + dir.string() +
                   " --no-progress --set calibration.max_evaluations=4 "
                   "--set calibration.profile_points=2")
                .code,
            0);
  const auto good = nlohmann::ordered_json::parse(read_all(dir / "summary.json"));
  auto with_correlation = good;
  with_correlation["correlation"] = nlohmann::ordered_json::array({nullptr});
  const std::vector<nlohmann::ordered_json> summaries = {
      with_correlation, with_leaves(good, nullptr), with_leaves(good, "x"),
      with_leaves(good, nlohmann::ordered_json::array({nullptr})), nlohmann::ordered_json(3)};
  for (const auto& s : summaries) {
    std::ofstream(dir / "summary.json") << s.dump();
    const CliRun r = aggfit("report " + dir.string());
    EXPECT_EQ(r.code, 0) << s.dump().substr(0, 200) << "\n" << r.err;
  }
  std::ofstream(dir / "summary.json") << "{\"parameters\": [";  // truncated
  EXPECT_EQ(aggfit("report " + dir.string()).code, 0);

  // No shell: a $TMPDIR with a quote and a command in it runs nothing, and the report's
  // scratch directory (mkdtemp in $TMPDIR) is gone afterwards, on success and on failure.
  const fs::path odd = temp("tmp'; touch pwned; '");
  fs::create_directories(odd);
  const fs::path pwned = fs::current_path() / "pwned";
  fs::remove(pwned);
  const std::string env = "TMPDIR=\"" + odd.string() + "\" ";
  const CliRun r =
      run_command(env + AGGFIT_BINARY + " report " + dir.string(), "aggfit_reliability_");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(pwned));
  EXPECT_FALSE(fs::exists(odd / "pwned"));
  EXPECT_TRUE(fs::is_empty(odd)) << "no scratch directory left";
  const CliRun full = run_command(
      "ulimit -f 4; trap '' XFSZ; " + env + "exec " + AGGFIT_BINARY + " report " + dir.string(),
      "aggfit_reliability_");
  EXPECT_EQ(full.code, 5) << full.err;
  EXPECT_TRUE(fs::is_empty(odd)) << "none left by a failed report either";
}

TEST(Reliability, ASecondRunIntoADirectoryInUseIsRefusedInOneLine) {
  // A slow indentation holds the directory; a second one into it is refused at once and
  // takes nothing from the first, which then completes.
  const std::string slow = write("slow.yaml", kModel);
  const fs::path dir = temp("busy");
  fs::remove_all(dir);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string out = dir.string();
    execl(AGGFIT_BINARY, AGGFIT_BINARY, "indent", slow.c_str(), "-o", out.c_str(), "--no-progress",
          "--set", "indentation.speed=0.01", static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int k = 0; k < 200 && !fs::exists(dir / ".aggfit.lock"); ++k) usleep(50000);
  usleep(200000);
  const CliRun second = aggfit("indent " + slow + " -o " + dir.string() + " --no-progress");
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(second.code, 5) << second.err;
  EXPECT_NE(second.err.find("another aggfit run is writing to this directory"), std::string::npos)
      << second.err;
  EXPECT_EQ(std::count(second.err.begin(), second.err.end(), '\n'), 1) << second.err;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::exists(dir / "run.h5"));
  // --wait queues behind a run instead.
  EXPECT_EQ(aggfit("indent " + slow + " -o " + dir.string() + " --no-progress --wait").code, 0);
}

// Every output a killed run can have left under a final name reads: HDF5 files open, JSON
// parses (a kill leaves the earlier file or the new one, never half of one).
void expect_readable(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n[0] == '.') continue;  // staging and the lock
    if (e.path().extension() == ".h5") {
      EXPECT_NO_THROW(Hdf5File(e.path().string(), Hdf5File::Mode::kRead)) << n;
    } else if (e.path().extension() == ".json") {
      EXPECT_FALSE(nlohmann::json::parse(read_all(e.path()), nullptr, false).is_discarded()) << n;
    }
  }
}

TEST(Reliability, KilledRunsLeaveReadableFilesAndTheNextRunCleansUp) {
  const std::string model = write("kill_model.yaml", kModel);
  const std::string cal = calibration_config();
  const std::string sweep =
      write("kill_sweep.yaml", std::string(kModel) +
                                   "sweep:\n  design: sobol-sequence\n  samples: 6\n  parameters:\n"
                                   "    - {path: bond.strength_factor, lower: 2, upper: 50}\n");
  std::string measured;
  for (const auto& e : fs::directory_iterator(std::string(AGGFIT_SOURCE_DIR) +
                                              "/data/measured/synthetic-silica-300"))
    if (e.path().extension() == ".txt") measured += " " + e.path().string();
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"indent", "indent " + model + " --no-progress --set indentation.speed=0.05"},
      {"import", "import" + measured},
      {"sweep", "sweep " + sweep + " --no-progress"},
      {"calibrate", "calibrate " + cal + " --no-progress --set calibration.max_evaluations=8"},
  };
  for (const auto& [name, args] : commands) {
    SCOPED_TRACE(name);
    const fs::path dir = temp("killed_" + name);
    for (const int ms : {30, 120, 400, 900}) {
      const std::string line = "exec " + std::string(AGGFIT_BINARY) + " " + args + " -o " +
                               dir.string() + " >/dev/null 2>&1";
      const pid_t pid = fork();
      if (pid == 0) {
        execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      usleep(static_cast<useconds_t>(ms) * 1000);
      kill(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      if (fs::exists(dir)) expect_readable(dir);
    }
    const CliRun done = aggfit(args + " -o " + dir.string());
    ASSERT_EQ(done.code, 0) << done.err;
    expect_readable(dir);
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      EXPECT_TRUE(n[0] != '.' || n == ".aggfit.lock") << "left behind: " << n;
      EXPECT_NE(n, "run.partial.h5");
    }
  }
}

// Whether process `pid` has a handler for SIGINT (the SigCgt mask of /proc/PID/status): a
// signal sent before aggfit installs its stop handler ends it by the default action, which on a
// loaded machine can be seconds after the fork.
bool catches_sigint(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("SigCgt:", 0) == 0)
      return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1u;
  return false;
}

// Runs `aggfit ARGS` with stderr to `err`, sends SIGINT once `ready()` and aggfit catches the
// signal (polled every 50 ms, at most 60 s) and returns the exit status as waitpid gives it.
int interrupted(const std::string& args, const fs::path& err, const std::function<bool()>& ready) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string line =
        "exec " + std::string(AGGFIT_BINARY) + " " + args + " 2>" + err.string();
    execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int k = 0; k < 1200 && !(ready() && catches_sigint(pid)); ++k) usleep(50000);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

TEST(Reliability, CtrlCStopsAnIndentationWithItsRecordSoFar) {
  const std::string slow = write("ctrl_c.yaml", kModel);
  const fs::path dir = temp("ctrl_c");
  fs::remove_all(dir);
  const fs::path err = temp("ctrl_c.err");
  // Once the punch moves (the first partial record is written after 3 s of it).
  const int status = interrupted(
      "indent " + slow + " -o " + dir.string() + " --no-progress --set indentation.speed=0.01", err,
      [&] { return fs::exists(dir / "run.partial.h5"); });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string message = read_all(err);
  EXPECT_NE(message.find("aggfit indent: stopped at step"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  Hdf5File partial((dir / "run.partial.h5").string(), Hdf5File::Mode::kRead);
  EXPECT_EQ(partial.read_double_attribute("/", "complete"), 0.0);
  EXPECT_FALSE(fs::exists(dir / "run.h5"));
}

// Finding 6: a run of hours is announced in its first seconds, in a log as on a terminal
// (stderr here is a file). At 1e-4 of the speed the 60-particle test needs about 3e7 steps;
// the notice names them, the time they take at the rate measured, and the memory.
TEST(Reliability, ALongRunIsAnnouncedInItsFirstSeconds) {
  const std::string slow = write("long_run.yaml", kModel);
  const fs::path dir = temp("long_run");
  fs::remove_all(dir);
  const fs::path err = temp("long_run.err");
  // The notice comes after 2 s of the punch's steps, the first partial record after 3 s; on a
  // loaded machine the two can come in either order, so the signal waits for both (the notice
  // whole: its line ended), within the minute interrupted() allows.
  const int status = interrupted(
      "indent " + slow + " -o " + dir.string() + " --set indentation.speed=5e-5", err, [&] {
        const std::string text = read_all(err);
        const std::size_t rate = text.find(" steps/s (");
        return fs::exists(dir / "run.partial.h5") && rate != std::string::npos &&
               text.find('\n', rate) != std::string::npos;
      });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string message = read_all(err);
  EXPECT_EQ(message.rfind("aggfit indent: 60 particles (about ", 0), 0u) << message;
  EXPECT_NE(message.find("steps: about "), std::string::npos) << message;
  EXPECT_NE(message.find(" steps/s ("), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 2) << message;
}

// Finding 6: what needs more memory than the machine has is refused before it starts.
TEST(Reliability, ARunLargerThanTheMachinesMemoryIsRefused) {
  if (available_memory() > 1e7 * kBytesPerParticle) GTEST_SKIP() << "a machine with > 160 GB";
  const std::string model = write("huge.yaml", kModel);
  for (const char* structure : {"fcc", "random"}) {
    const fs::path dir = temp(std::string("huge_") + structure);
    const CliRun r = run_aggfit("indent " + model + " -o " + dir.string() +
                                " --set aggregate.particle_count=10000000 --set "
                                "aggregate.structure=" +
                                structure);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("aggregate.particle_count: 1e+07 particles need about 160 GB"),
              std::string::npos)
        << r.err;
  }
}

// Issue 20: every long command stops on Ctrl-C in one line with exit code 130, and leaves
// no file (their outputs appear only when they complete; indent and the studies keep a
// record, tested above and in the kill tests).
TEST(Reliability, EveryLongCommandStopsOnCtrlCInOneLineAndLeavesNothing) {
  const std::string model = write("stop_model.yaml", kModel);
  const std::string tiny = write("stop_tiny.yaml", kTinySimulation);
  const std::string synth =
      write("stop_synth.yaml", std::string(kModel) + "synthetic: {curves: 4}\n");
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"simulate " + tiny + " --set 'simulate.duration=1 ms'", "aggfit simulate: stopped at step"},
      {"generate " + model + " --set aggregate.particle_count=3000",
       "aggfit generate: stopped while"},
      {"synthesize " + synth + " --set indentation.speed=0.005 --threads 2",
       "aggfit synthesize: stopped after"},
      {"indent " + model + " --speed-study --speed-levels 2 --set indentation.speed=0.005",
       "aggfit indent --speed-study: stopped after"},
  };
  int k = 0;
  for (const auto& [command, says] : commands) {
    SCOPED_TRACE(command);
    const fs::path dir = temp("stop_" + std::to_string(k));
    const fs::path err = temp("stop_" + std::to_string(k++) + ".err");
    fs::remove_all(dir);
    const auto start = std::chrono::steady_clock::now();
    const int status =  // 3 s: well into the run
        interrupted(command + " -o " + dir.string() + " --no-progress", err, [&] {
          return std::chrono::steady_clock::now() - start > std::chrono::seconds(3);
        });
    ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const std::string message = read_all(err);
    EXPECT_EQ(message.rfind(says, 0), 0u) << message;
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
    if (fs::exists(dir)) {
      EXPECT_TRUE(files_of(dir).empty()) << "left behind: " << files_of(dir).begin()->first;
    }
  }
}

// A sweep whose first run fails (its aggregation cannot settle to 1e-30 of the drift energy in 1e5
// steps) still writes its sweep.h5: the failed run's curve row is NaN, as wide as the others (it
// was "bad shape for /curves", seen when every MPI worker of a sweep was lost).
TEST(Reliability, ASweepWhoseFirstRunFailsWritesItsFiles) {
  const std::string cfg = write("failing_sweep.yaml", std::string(kModel) + R"(sweep:
  design: one-at-a-time
  parameters:
    - {path: aggregate.settle_energy, values: "1e-30, 1e-4", reference: 1e-30}
)");
  const fs::path dir = temp("failing_sweep");
  fs::remove_all(dir);
  const CliRun r = run_aggfit("sweep " + cfg + " -o " + dir.string() +
                              " --no-progress --set aggregate.max_steps=100000");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_all(dir / "summary.json"));
  EXPECT_EQ(j["failed"], 1);  // the reference run (its row of value 1e-30 repeats it)
  Hdf5File h5((dir / "sweep.h5").string(), Hdf5File::Mode::kRead);
  std::size_t width = 0;
  const std::vector<double> curves = h5.read_doubles("/curves", &width);
  const std::vector<std::int64_t> ok = h5.read_integers("/ok");
  ASSERT_EQ(ok.size(), 3u);
  ASSERT_EQ(curves.size(), ok.size() * width);
  EXPECT_GT(width, 0u);
  for (std::size_t k = 0; k < ok.size(); ++k)
    EXPECT_EQ(std::isnan(curves[k * width]), ok[k] == 0) << "run " << k;
}

}  // namespace
}  // namespace aggfit::testing
