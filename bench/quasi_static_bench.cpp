// What the quasi-static control (MODEL.md §6a) costs and what it changes: one aggregate, one
// equilibrated start (relaxed once on all threads, then shared through the relaxed-start cache),
// and a list of cases, each a set of config overrides, run one thread each, side by side. Per
// case it prints the steps, the wall time, the holds (count, unrelaxed, total and median time),
// the features, MODEL.md §6a's checks, and the largest |F/F_max| difference from the first case
// over both branches (a 201-point grid of h/h_max, as the speed study compares).
//
//   build/release/bench/quasi_static_bench CONFIG AGGREGATE.h5 [--threads N] [--holds]
//       [--set K=V]... --case NAME [K=V ...] --case NAME [K=V ...] ...
//
// --set applies to every case; a case's own overrides follow its name; --holds lists every
// hold (where, how long, bonds broken during it, kinetic energy at its beginning and end);
// --budget says where each case's steps went (docs/performance.md, "Where the steps go"): the
// equilibrated start, the approach, the loading at the set speed and below it (governed by the
// inertial number or slowed by the ramp), the holds, the unloading at the set speed and below
// it (the balanced elastic recovery, the ramp), with the punch travel of each. Example
// (docs/ quasi-static.md): the hold damping on the paper aggregate's first 25 nm,
//   quasi_static_bench configs/paper.yaml data/aggregates/paper-random-3300.h5
//       --set indentation.max_displacement=25nm --case a0.3 --case a0.9
//       indentation.quasi_static.hold_damping=0.9
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"
#include "engine/protocol/indentation_summary.hpp"
#include "engine/protocol/relaxed_start.hpp"

using namespace aggfit;

namespace {

struct Case {
  std::string name;
  std::vector<std::string> sets;
  IndentationResult result;
  std::string error;
  double wall = 0;
  double speed = 0;  // indentation.speed, m/s
};

// Median hold duration: the recorder marks each hold's beginning and end with a sample.
double median_hold(const IndentationResult& r) {
  std::vector<double> holds;
  double began = -1;
  for (const IndentationSample& x : r.series) {
    if (x.hold == HoldMark::kBegan) began = x.time;
    if (x.hold == HoldMark::kEnded && began >= 0) {
      holds.push_back(x.time - began);
      began = -1;
    }
  }
  if (holds.empty()) return 0.0;
  std::sort(holds.begin(), holds.end());
  return holds[holds.size() / 2];
}

// Where a run's steps went, from its samples: each interval between two samples belongs to the
// phase of the sample that opens it (a sample's punch speed holds until the next one).
void print_budget(const Case& c) {
  const IndentationResult& r = c.result;
  const double v_set = c.speed;
  enum { kApproach, kLoadFull, kLoadSlow, kHold, kUnloadFull, kUnloadSlow, kPhases };
  static const char* const kName[kPhases] = {"approach", "loading at v",   "loading < v",
                                             "holds",    "unloading at v", "unloading < v"};
  double time[kPhases] = {}, travel[kPhases] = {};
  bool holding = false;
  for (std::size_t k = 0; k + 1 < r.series.size(); ++k) {
    const IndentationSample& a = r.series[k];
    const IndentationSample& b = r.series[k + 1];
    if (a.hold == HoldMark::kBegan) holding = true;
    if (a.hold == HoldMark::kEnded) holding = false;
    const bool full = std::fabs(a.punch_speed) >= 0.95 * v_set;
    const int phase = holding       ? kHold
                      : a.unloading ? (full ? kUnloadFull : kUnloadSlow)
                      : a.h < 0.0   ? kApproach
                      : full        ? kLoadFull
                                    : kLoadSlow;
    time[phase] += b.time - a.time;
    travel[phase] += std::fabs(b.h - a.h);
  }
  const double total = r.steps > 0 ? static_cast<double>(r.steps) : 1.0;
  std::printf("%s steps: equilibrated start %llu; test %llu (the least at v: %llu)\n",
              c.name.c_str(), static_cast<unsigned long long>(r.equilibration_steps),
              static_cast<unsigned long long>(r.steps),
              static_cast<unsigned long long>(r.planned_steps));
  for (int k = 0; k < kPhases; ++k) {
    const double steps = time[k] / r.time_step;
    std::printf("  %-15s %9.0f steps %5.1f %%  %7.1f nm  mean %.3g m/s\n", kName[k], steps,
                100.0 * steps / total, travel[k] * 1e9, time[k] > 0 ? travel[k] / time[k] : 0.0);
  }
}

int usage() {
  std::fprintf(stderr,
               "usage: quasi_static_bench CONFIG AGGREGATE.h5 [--threads N] [--holds] [--budget] "
               "[--set K=V]... --case NAME [K=V ...] ...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) return usage();
  try {
    Config base = Config::from_file(argv[1], aggfit_schema());
    const Aggregate aggregate = load_aggregate(argv[2]);
    int threads = 2;
    bool list_holds = false, budget = false;
    std::vector<Case> cases;
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--threads" && i + 1 < argc) {
        threads = std::max(1, std::atoi(argv[++i]));
      } else if (a == "--holds") {
        list_holds = true;
      } else if (a == "--budget") {
        budget = true;
      } else if (a == "--set" && i + 1 < argc) {
        base.apply_override(argv[++i]);
      } else if (a == "--case" && i + 1 < argc) {
        cases.push_back({argv[++i], {}, {}, {}, 0.0, 0.0});
      } else if (!cases.empty() && a.find('=') != std::string::npos) {
        cases.back().sets.push_back(a);
      } else {
        return usage();
      }
    }
    if (cases.empty()) return usage();
    for (const Case& c : cases)  // a bad override fails now, not after the relaxation
      for (const std::string& s : c.sets) Config(base).apply_override(s);

    std::printf("quasi_static_bench on %s, %d threads, %zu particles\n", bench::cpu_model().c_str(),
                threads, aggregate.size());
    auto t0 = std::chrono::steady_clock::now();
    {
      Config relax = base;
      relax.apply_override("parallel.threads=" + std::to_string(threads));
      const RelaxedStart start = relaxed_start(relax, aggregate);
      std::printf("equilibrated start: %llu steps, %.1f s, kinetic/cohesive %.2e%s\n",
                  static_cast<unsigned long long>(start.steps), bench::seconds_since(t0),
                  start.kinetic_ratio, start.converged ? "" : " (not converged)");
    }
    std::fflush(stdout);
#pragma omp parallel for schedule(dynamic) num_threads(threads)
    for (std::size_t k = 0; k < cases.size(); ++k) {
      Case& c = cases[k];
      const auto tc = std::chrono::steady_clock::now();
      try {
        Config cfg = base;
        for (const std::string& s : c.sets) cfg.apply_override(s);
        cfg.apply_override("parallel.threads=1");
        c.speed = cfg.number("indentation.speed");
        c.result = run_indentation(cfg, aggregate);
      } catch (const std::exception& e) {
        c.error = e.what();
      }
      c.wall = bench::seconds_since(tc);
    }
    std::printf("%-12s %9s %8s %6s %5s %9s %9s %10s %9s %8s %8s %10s %9s %7s %8s\n", "case",
                "steps", "wall_s", "holds", "unrel", "hold_us", "med_ns", "F_max_uN", "Ep/Eel",
                "n/n0", "KE>1%", "qs_from_nm", "KE/W_max", "unload", "dF_vs_1");
    const std::vector<double> first =
        cases[0].error.empty() ? normalized_curve(cases[0].result) : std::vector<double>{};
    for (const Case& c : cases) {
      if (!c.error.empty()) {
        std::printf("%-12s failed: %s\n", c.name.c_str(), c.error.c_str());
        continue;
      }
      const IndentationResult& r = c.result;
      const Features f = features_of(r);
      double diff = 0;
      if (!first.empty()) {
        const std::vector<double> v = normalized_curve(r);
        for (std::size_t i = 0; i < v.size(); ++i)
          diff = std::max(diff, std::fabs(v[i] - first[i]));
      }
      std::printf(
          "%-12s %9llu %8.1f %6zu %5zu %9.3f %9.1f %10.4g %9.4g %8.4f %8.3f %10.1f %9.3g %7zu "
          "%8.3f\n",
          c.name.c_str(), static_cast<unsigned long long>(r.steps), c.wall, r.holds,
          r.unrelaxed_holds, r.hold_time * 1e6, median_hold(r) * 1e9, f.max_force * 1e6,
          f.plastic_over_elastic(), f.intact_fraction, r.kinetic_exceedance_fraction,
          r.quasi_static_from * 1e9, r.kinetic_to_work_ratio_max, r.unloading.h.size(), diff);
    }
    if (list_holds)  // each hold: where, how long, what broke during it
      for (const Case& c : cases) {
        std::printf("%s holds: h_nm duration_ns bonds_broken KE_begin_J KE_end_J\n",
                    c.name.c_str());
        const IndentationSample* began = nullptr;
        for (const IndentationSample& x : c.result.series) {
          if (x.hold == HoldMark::kBegan) began = &x;
          if (x.hold == HoldMark::kEnded && began != nullptr) {
            std::printf("  %8.2f %10.1f %6lld %10.3g %10.3g\n", began->h * 1e9,
                        (x.time - began->time) * 1e9,
                        static_cast<long long>(x.broken_bonds - began->broken_bonds),
                        began->kinetic_energy, x.kinetic_energy);
            began = nullptr;
          }
        }
      }
    if (budget)
      for (const Case& c : cases)
        if (c.error.empty()) print_budget(c);
    std::printf("total %.1f s\n", bench::seconds_since(t0));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quasi_static_bench: %s\n", e.what());
    return 1;
  }
}
