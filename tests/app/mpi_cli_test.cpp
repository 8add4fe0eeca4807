// aggfit calibrate and sweep under `mpirun -n 3 --oversubscribe` (rank 0 and two worker
// ranks on this machine): the same outputs as the OpenMP backend bit for bit, a worker killed
// mid-study loses only its candidate, a sweep killed under OpenMP completes under MPI without
// running its journaled candidates again, errors reach the user once with the exit code.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/io/hdf5_file.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/close.hpp"
#include "tests/support/study.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

// Open MPI refuses root unless told; CI runs as root. One machine: shared memory only (no
// network interfaces to probe), and without single copy, which needs ptrace rights that
// containers often lack.
const bool kEnvironment = [] {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  setenv("OMPI_MCA_btl", "self,vader", 1);
  setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 1);
  return true;
}();

fs::path temp(const std::string& name) { return test_temp("aggfit_mpi_", name); }
CliRun aggfit(const std::string& args) { return run_aggfit(args, "aggfit_mpi_"); }
std::string mpirun(int ranks, const std::string& extra = "") {
  return std::string(AGGFIT_MPIEXEC) + " -n " + std::to_string(ranks) + " --oversubscribe " +
         extra + " " + AGGFIT_BINARY;
}
CliRun under_mpi(const std::string& args, const std::string& extra = "") {
  return run_command(mpirun(3, extra) + " " + args, "aggfit_mpi_");
}

// Every journal dataset that does not hold wall times, as raw numbers.
void expect_same_journal(const fs::path& a, const fs::path& b) {
  Hdf5File fa((a / "journal.h5").string(), Hdf5File::Mode::kRead);
  Hdf5File fb((b / "journal.h5").string(), Hdf5File::Mode::kRead);
  EXPECT_EQ(fa.read_integers("/key"), fb.read_integers("/key"));
  for (const char* d : {"/x", "/objective", "/features", "/curve"})
    EXPECT_TRUE(BitwiseEqual(fa.read_doubles(d), fb.read_doubles(d))) << d;
}

// 60-particle models: about 0.1 s a candidate.
const char* kModel =
    "aggregate: {structure: random, particle_count: 60}\n"
    "indentation: {speed: 0.5 m/s, max_displacement: 50 nm, quasi_static: {kinetic_limit: 0, "
    "inertial_limit: 0, force_balance: 0}, equilibrate: {kinetic_tolerance: 1e-10}}\n";

// `seeds` aggregate seeds per run: each is a unit of work of its own.
std::string sweep_config(const std::string& name, int samples, int seeds = 1) {
  const fs::path p = temp(name);
  std::ofstream(p) << kModel
                   << "sweep:\n"
                      "  design: sobol-sequence\n"
                      "  aggregate_seeds: "
                   << seeds << "\n  samples: " << samples
                   << "\n"
                      "  parameters:\n"
                      "    - {path: bond.strength_factor, lower: 2, upper: 50}\n"
                      "    - {path: bond.stiffness_factor, lower: 0.5, upper: 2}\n";
  return p.string();
}

std::string calibration_config(const std::string& driver) {
  const fs::path p = temp("cal.yaml");
  std::ofstream(p) << kModel << "calibration:\n  data: " << AGGFIT_SOURCE_DIR
                   << "/data/measured/synthetic-silica-300\n"
                      "  parameters:\n"
                      "    - {path: bond.strength_factor, lower: 3, upper: 300, scale: log}\n"
                      "    - {path: bond.stiffness_factor, lower: 0.1, upper: 10, scale: log}\n"
                      "  driver: "
                   << driver
                   << "\n"
                      "  aggregate_seeds: 2\n"
                      "  nlopt: {starts: 2}\n"
                      "  max_evaluations: 12\n"
                      "  profile_points: 3\n"
                      "  fresh_seeds: 2\n";
  return p.string();
}

// A worker rank's process: its command line names `out` and its environment rank 2.
pid_t find_rank_once(const fs::path& out, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  std::error_code ec;  // processes come and go while /proc is listed
  for (auto it = fs::directory_iterator("/proc", ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const fs::directory_entry& e = *it;
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_all(e.path() / "cmdline");
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    if (cmdline.rfind(AGGFIT_BINARY, 0) != 0 || cmdline.find(out.string()) == std::string::npos)
      continue;
    std::string env = read_all(e.path() / "environ");
    std::size_t at = 0;
    while (at < env.size()) {
      const std::size_t end = env.find('\0', at);
      if (env.compare(at, end - at, want) == 0) return static_cast<pid_t>(std::stol(name));
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
  return -1;
}

// The rank's process, looked for again for up to 20 s: under a slow (sanitizer) build the
// launcher may still be starting it when the journal already has entries.
pid_t find_rank(const fs::path& out, int rank) {
  for (int k = 0; k < 200; ++k) {
    if (const pid_t p = find_rank_once(out, rank); p > 0) return p;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return -1;
}

TEST(MpiCli, SweepGivesTheOpenMpResult) {
  const std::string cfg = sweep_config("sweep.yaml", 8, 3);
  const fs::path omp = temp("omp"), mpi = temp("mpi");
  fs::remove_all(omp);
  fs::remove_all(mpi);
  const CliRun a = aggfit("sweep " + cfg + " -o " + omp.string() + " --threads 2 --no-progress");
  ASSERT_EQ(a.code, 0) << a.err;
  const CliRun b = under_mpi("sweep " + cfg + " -o " + mpi.string() + " --threads 1 --no-progress");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(b.out.find("of 2 MPI worker ranks"), std::string::npos) << b.out;
  EXPECT_EQ(read_all(omp / "table.csv"), read_all(mpi / "table.csv"));
  const auto ja = summary(omp), jb = summary(mpi);
  EXPECT_EQ(ja["results"], jb["results"]);
  EXPECT_EQ(ja["backend"], "openmp");
  EXPECT_EQ(jb["backend"], "mpi");
  EXPECT_EQ(jb["mpi"]["ranks"], 3);
  EXPECT_EQ(jb["simulated"], 8);
  expect_same_journal(omp, mpi);
}

TEST(MpiCli, CalibrationGivesTheOpenMpResult) {
  // Two concurrent multi-starts (NLopt) and Jacobian batches (Ceres) through the workers, two
  // aggregate seeds per candidate (runs spread over the workers, combined on rank 0).
  for (const std::string driver : {"nlopt:LN_SBPLX", "ceres"}) {
    const std::string cfg = calibration_config(driver);
    const fs::path omp = temp("cal-omp"), mpi = temp("cal-mpi");
    fs::remove_all(omp);
    fs::remove_all(mpi);
    const CliRun a =
        aggfit("calibrate " + cfg + " -o " + omp.string() + " --threads 2 --no-progress");
    ASSERT_EQ(a.code, 0) << a.err;
    const CliRun b =
        under_mpi("calibrate " + cfg + " -o " + mpi.string() + " --threads 1 --no-progress");
    ASSERT_EQ(b.code, 0) << b.err;
    auto ja = summary(omp), jb = summary(mpi);
    EXPECT_EQ(jb["backend"], "mpi");
    for (const char* k : {"wall_seconds", "date", "backend", "mpi"}) ja.erase(k), jb.erase(k);
    EXPECT_EQ(ja, jb) << driver;  // parameters, intervals, profiles, fresh seeds, counts
    expect_same_journal(omp, mpi);
    // The same but for the thread count each process was given (--threads 2 against 1).
    std::string calibrated = read_all(omp / "calibrated.yaml");
    const std::string two = "parallel:\n  threads: 2", one = "parallel:\n  threads: 1";
    ASSERT_NE(calibrated.find(two), std::string::npos);
    calibrated.replace(calibrated.find(two), two.size(), one);
    EXPECT_EQ(calibrated, read_all(mpi / "calibrated.yaml"));
  }
}

// The sweep of `cfg` into `out` on two worker ranks, started in the background with its
// stderr in `err`; returns the shell's pid. --enable-recovery: Open MPI keeps the other ranks
// running when one dies. A worker is declared lost when a run of its takes longer than the
// timeout: 5 s is 50 runs of these sweeps, but under the sanitizers a worker's first run (its
// equilibrated start) takes longer, and every worker would be lost.
pid_t start_recoverable_sweep(const std::string& cfg, const fs::path& out, const fs::path& err) {
#if defined(__SANITIZE_ADDRESS__)
  const char* timeout = "60";
#else
  const char* timeout = "5";
#endif
  const std::string cmd = mpirun(3, "--enable-recovery") + " sweep " + cfg + " -o " + out.string() +
                          " --threads 1 --no-progress --worker-timeout " + timeout;
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", (cmd + " >/dev/null 2>" + err.string()).c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

TEST(MpiCli, AKilledWorkerLosesOnlyItsRuns) {
  const std::string cfg = sweep_config("sweep.yaml", 40);
  const fs::path omp = temp("omp"), mpi = temp("mpi");
  fs::remove_all(omp);
  fs::remove_all(mpi);
  ASSERT_EQ(aggfit("sweep " + cfg + " -o " + omp.string() + " --no-progress").code, 0);
  const fs::path err = temp("killed.err");
  const pid_t pid = start_recoverable_sweep(cfg, mpi, err);
  wait_for_journal(mpi, 4);
  const pid_t worker = find_rank(mpi, 2);
  ASSERT_GT(worker, 0) << "no rank 2 found";
  kill(worker, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << read_all(err);
  EXPECT_NE(read_all(err).find("MPI rank 2 on"), std::string::npos) << read_all(err);
  const auto j = summary(mpi);
  EXPECT_EQ(j["mpi"]["lost_workers"], 1);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_EQ(j["simulated"], 40);  // the lost candidate ran again on rank 1, once journaled
  EXPECT_EQ(read_all(omp / "table.csv"), read_all(mpi / "table.csv"));
}

TEST(MpiCli, ASweepThatLosesEveryWorkerFailsAndKeepsItsJournal) {
  // Both worker ranks killed: the sweep has not run what it was asked, so rank 0 ends with
  // exit code 4 and no summary (before: a summary of every remaining run "failed"), and its
  // journal resumes under OpenMP to the uninterrupted table. (Open MPI's mpirun returns 0
  // under --enable-recovery whatever its ranks return, so the code itself is not seen here.)
  const std::string cfg = sweep_config("sweep.yaml", 40);
  const fs::path omp = temp("omp-all"), mpi = temp("mpi-all");
  fs::remove_all(omp);
  fs::remove_all(mpi);
  ASSERT_EQ(aggfit("sweep " + cfg + " -o " + omp.string() + " --no-progress").code, 0);
  const fs::path err = temp("all-killed.err");
  const pid_t pid = start_recoverable_sweep(cfg, mpi, err);
  wait_for_journal(mpi, 4);
  const pid_t one = find_rank(mpi, 1), two = find_rank(mpi, 2);
  ASSERT_GT(one, 0) << "no rank 1 found";
  ASSERT_GT(two, 0) << "no rank 2 found";
  kill(one, SIGKILL);
  kill(two, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(read_all(err).find("every MPI worker rank was lost (2 of 2)"), std::string::npos)
      << read_all(err);
  EXPECT_FALSE(fs::exists(mpi / "summary.json"));
  ASSERT_TRUE(fs::exists(mpi / "journal.h5"));
  const CliRun resumed = aggfit("sweep " + cfg + " -o " + mpi.string() + " --no-progress --json");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_GT(nlohmann::json::parse(resumed.out)["resumed"].get<long>(), 0);
  EXPECT_EQ(read_all(omp / "table.csv"), read_all(mpi / "table.csv"));
}

TEST(MpiCli, SweepKilledUnderOpenMpCompletesUnderMpi) {
  const std::string cfg = sweep_config("sweep.yaml", 40);
  const fs::path whole = temp("whole"), killed = temp("killed");
  fs::remove_all(whole);
  fs::remove_all(killed);
  ASSERT_EQ(aggfit("sweep " + cfg + " -o " + whole.string() + " --no-progress").code, 0);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string o = killed.string();
    execl(AGGFIT_BINARY, AGGFIT_BINARY, "sweep", cfg.c_str(), "-o", o.c_str(), "--threads", "1",
          "--no-progress", static_cast<char*>(nullptr));
    _exit(127);
  }
  wait_for_journal(killed, 5);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::size_t kept = journal_entries(killed);
  ASSERT_GE(kept, 5u);
  ASSERT_LT(kept, 40u);
  EXPECT_FALSE(fs::exists(killed / "summary.json"));
  const CliRun r =
      under_mpi("sweep " + cfg + " -o " + killed.string() + " --threads 1 --no-progress");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = summary(killed);
  EXPECT_EQ(j["simulated"].get<std::size_t>(), 40 - kept);
  EXPECT_EQ(j["cache_hits"].get<std::size_t>(), kept);
  EXPECT_EQ(read_all(whole / "table.csv"), read_all(killed / "table.csv"));
}

TEST(MpiCli, Sigusr1StopsCleanlyWithTheBestSoFar) {
  // mpirun ends every rank on SIGTERM, but forwards SIGUSR1: rank 0 stops handing out runs, the
  // workers finish theirs, and the outputs are written with exit code 130.
  const std::string cfg = sweep_config("sweep.yaml", 400);
  const fs::path out = temp("stopped");
  fs::remove_all(out);
  const pid_t pid = fork();
  if (pid == 0) {
    // exec: the signal goes to mpirun itself.
    const std::string cmd = "exec " + mpirun(3) + " sweep " + cfg + " -o " + out.string() +
                            " --threads 1 --no-progress >/dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  wait_for_journal(out, 3);
  kill(pid, SIGUSR1);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto j = summary(out);
  EXPECT_TRUE(j["stopped"].get<bool>());
  EXPECT_GE(j["simulated"].get<int>(), 3);
  EXPECT_LT(j["simulated"].get<int>(), 400);
  EXPECT_EQ(j["simulated"].get<std::size_t>(), journal_entries(out));  // every finished run kept
}

TEST(MpiCli, ErrorsAreReportedOnceWithTheExitCode) {
  const std::string cfg = sweep_config("sweep.yaml", 4);
  const CliRun r = under_mpi("sweep " + cfg + " -o " + temp("bad").string() +
                             " --no-progress --set sweep.parameters.0.upper=-1");
  EXPECT_EQ(r.code, 2);
  const std::string needle = "aggfit: config error:";
  const std::size_t first = r.err.find(needle);
  ASSERT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(needle, first + 1), std::string::npos) << r.err;  // rank 0 only
  EXPECT_NE(r.err.find("sweep.parameters.0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(temp("bad") / "summary.json"));
}

TEST(MpiCli, OtherCommandsRunOnceOnRankZero) {
  const fs::path out = temp("generate");
  fs::remove_all(out);
  const fs::path cfg = temp("gen.yaml");
  std::ofstream(cfg) << "aggregate: {structure: random, particle_count: 40}\n";
  const CliRun r = under_mpi("generate " + cfg.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("only calibrate and sweep use several MPI ranks"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "aggregate.h5"));
}

}  // namespace
}  // namespace aggfit::testing
