// Calibration benchmark (issue: step 5): (1) the parallel efficiency of candidate evaluation,
// a batch of independent candidates at 1 thread against T threads; (2) a twin calibration:
// data made by aggfit at known N and Nsf, recovered by global+local, with evaluations, wall
// time and recovered against true values. Prints the machine.
//
//   calibration_bench [particles=300] [evaluations=30] [threads=2]
//   calibration_bench 3300 40 2      # the paper-size aggregate (about an hour on 2 cores)
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/bench_util.hpp"
#include "calibrate/core/calibration.hpp"
#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"

using namespace aggfit;

int main(int argc, char** argv) {
  const int particles = argc > 1 ? std::atoi(argv[1]) : 300;
  const int evaluations = argc > 2 ? std::atoi(argv[2]) : 30;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
  const std::string yaml =
      "aggregate: {structure: random, particle_count: " + std::to_string(particles) +
      "}\n"
      "bond: {strength_factor: 25, stiffness_factor: 1}\n"
      "indentation: {max_displacement: " +
      std::string(particles >= 3300 ? "600" : "150") +
      " nm}\n"
      "calibration:\n"
      "  parameters:\n"
      "    - {path: bond.strength_factor, lower: 5, upper: 100, scale: log}\n"
      "    - {path: bond.stiffness_factor, lower: 0.2, upper: 5, scale: log}\n"
      "  driver: global+local\n"
      "  aggregate_seeds: 1\n"
      "  max_evaluations: " +
      std::to_string(evaluations) +
      "\n"
      "  profile_points: 0\n"
      "  fresh_seeds: 0\n"
      "  global: {points: " +
      std::to_string(std::max(4, evaluations / 2)) + ", refine: 2, local: ceres}\n";
  const Config c = Config::from_yaml(yaml, "calibration_bench", aggfit_schema());
  std::printf("machine: %s, %u hardware threads\n", bench::cpu_model().c_str(),
              static_cast<unsigned>(omp_get_num_procs()));
  std::printf("model: random aggregate of %d particles, truth N = 25, Nsf = 1\n", particles);

  auto t0 = std::chrono::steady_clock::now();
  const MeasuredTarget target = simulated_target(c, {1}, 50, "fixed-reference");
  std::printf("truth simulation (with the aggregate): %.3g s\n", bench::seconds_since(t0));

  // (1) Throughput: 4T independent candidates of equal cost (N differs in the 6th digit, so
  // none is a cache hit and all break the same bonds) on 1 thread, then on T threads.
  std::vector<Candidate> batch;
  for (int k = 0; k < 4 * threads; ++k)
    batch.push_back({{25.0 * (1.0 + 1e-6 * k), 1.0}, {1}, "bench", {0, k, 0, 0}});
  double wall[2] = {0, 0};
  const int widths[2] = {1, threads};
  for (int w = 0; w < 2; ++w) {
    Calibration cal(c, target, "", widths[w]);
    Journal journal("", cal.objective().config_hash(), {"a", "b"}, "bench");
    OpenMpEvaluator ev(cal.objective(), journal, widths[w]);
    ev.evaluate({batch[0]});  // build the aggregate first: not part of the throughput
    Journal fresh("", cal.objective().config_hash(), {"a", "b"}, "bench");
    OpenMpEvaluator timed(cal.objective(), fresh, widths[w]);
    t0 = std::chrono::steady_clock::now();
    timed.evaluate(batch);
    wall[w] = bench::seconds_since(t0);
    std::printf("batch of %zu candidates on %d thread(s): %.3g s (%.3g s per candidate)\n",
                batch.size(), widths[w], wall[w], wall[w] / static_cast<double>(batch.size()));
  }
  std::printf("parallel efficiency at %d threads: %.1f %% (goal >= 90 %%)\n", threads,
              100.0 * wall[0] / (wall[1] * threads));

  // (2) Twin calibration on the same aggregate seed as the data.
  t0 = std::chrono::steady_clock::now();
  Calibration cal(c, target, "", threads);
  const CalibrationResult r = cal.run();
  std::printf(
      "twin calibration (global+local, %d threads): %d evaluations, %ld simulated, %.3g s, "
      "objective %.3g\n",
      threads, r.evaluations, r.simulated, bench::seconds_since(t0), r.objective);
  const double truth[] = {25.0, 1.0};
  for (std::size_t k = 0; k < r.parameters.size(); ++k)
    std::printf("  %-22s %.5g (truth %.5g, %+.2f %%), 95 %% interval [%.4g, %.4g]\n",
                r.parameters[k].path.c_str(), r.parameters[k].value, truth[k],
                100.0 * (r.parameters[k].value / truth[k] - 1.0), r.parameters[k].ci_low,
                r.parameters[k].ci_high);
  for (const auto& f : r.flags) std::printf("  flag: %s\n", f.c_str());
  return 0;
}
