// aggfit synthesize CONFIG -o DIR: simulated indentations of `synthetic.curves` aggregates
// (seeds first_seed, first_seed + 1, ...) written as TriboScan-style quasi-static .txt files
// with a stated noise model, so that the import path and calibrations can be tested on data
// whose truth is known (docs/experimental-data.md).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "app/commands.hpp"
#include "app/config_loading.hpp"
#include "app/progress.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "engine/analysis/resample.hpp"
#include "engine/core/checked.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"
#include "engine/io/output_dir.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"
#include "engine/protocol/indentation_summary.hpp"

namespace aggfit::cli {
namespace {

double normal(Random& r) {
  const double u1 = 1.0 - r.uniform(), u2 = r.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// F of a simulated branch at depth h (linear interpolation; 0 outside).
double force_at(const Branch& b, double h) { return resample(b, {h}, 1.0, 1.0)[0]; }

struct Test {
  std::int64_t seed = 0;
  IndentationResult result;
  std::string error;
  std::string file;
  double contact_offset = 0, drift_rate = 0;
  std::size_t points = 0;
};

// The instrument record of one simulated test: approach, load, hold, unload segments,
// separated by empty lines, in nm, µN (Latin-1 µ, as older TriboScan exports) and s.
std::string instrument_file(const Config& c, Test& t) {
  const IndentationResult& r = t.result;
  Random rng(static_cast<std::uint64_t>(c.integer("synthetic.noise_seed")) * 1000003u +
             static_cast<std::uint64_t>(t.seed));
  const double rate = c.number("synthetic.rate"), dt = c.number("synthetic.sample_interval");
  const double approach = c.number("synthetic.approach"), hold = c.number("synthetic.hold");
  const double sh = c.number("synthetic.depth_noise"), sf = c.number("synthetic.force_noise");
  const double offset = c.number("synthetic.force_offset");
  t.contact_offset = c.number("synthetic.contact_scatter") * normal(rng);
  t.drift_rate = c.number("synthetic.drift_rate") * normal(rng);
  const double h_max = r.max_displacement;
  double h_end = h_max;  // where the unloading force has gone
  for (std::size_t k = 0; k < r.unloading.size(); ++k) h_end = std::min(h_end, r.unloading.h[k]);
  struct Phase {
    double h0, h1, duration;
    int kind;  // 0 approach, 1 load, 2 hold, 3 unload
  };
  const Phase phases[] = {{-approach, 0.0, approach / rate, 0},
                          {0.0, h_max, h_max / rate, 1},
                          {h_max, h_max, hold, 2},
                          {h_max, h_end, (h_max - h_end) / rate, 3}};
  std::ostringstream body;
  char line[128];
  double time = 0;
  std::size_t points = 0;
  for (const Phase& p : phases) {
    if (p.duration <= 0) continue;
    const auto n = static_cast<std::size_t>(
        checked_count(std::floor(p.duration / dt), 1e8,
                      "synthetic.rate, synthetic.sample_interval, synthetic.hold", "samples",
                      "in one phase of the test"));
    for (std::size_t k = 0; k < n; ++k, time += dt) {
      const double s = static_cast<double>(k) / static_cast<double>(n);
      const double h = p.h0 + s * (p.h1 - p.h0);
      double f = 0;
      if (p.kind == 1) f = force_at(r.loading, h);
      if (p.kind == 2) f = r.loading.f.back();
      if (p.kind == 3) f = force_at(r.unloading, h);
      const double h_rec = h + t.contact_offset + t.drift_rate * time + sh * normal(rng);
      const double f_rec = f + offset + sf * normal(rng);
      std::snprintf(line, sizeof line, "%.6f\t%.6f\t%.6f\n", h_rec * 1e9, f_rec * 1e6, time);
      body << line;
      ++points;
    }
    body << "\n";
  }
  t.points = points;
  std::ostringstream file;
  file << "Synthetic aggfit test, aggregate seed " << t.seed << "\n\n"
       << "Number of Points = " << points << "\n"
       << "Depth (nm)\tLoad (\xB5N)\tTime (s)\n"
       << body.str();
  std::string text = file.str();
  if (!text.empty() && text.back() == '\n')
    text.pop_back();  // no empty line after the last segment
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text + "\n";
}

}  // namespace

int run_synthesize(const CommonOptions& o) {
  const Config base = load_config(o);
  // From the start: a signal during the set-up (a packing, an aggregate) stops at the first
  // progress report instead of killing the process.
  StopSignals stop_signals;
  const auto count = static_cast<std::size_t>(base.integer("synthetic.curves"));
  std::vector<Test> tests(count);
  for (std::size_t k = 0; k < count; ++k)
    tests[k].seed = base.integer("synthetic.first_seed") + static_cast<std::int64_t>(k);
  OutputDir out(o.output, lock_mode(o.wait));
  const int threads =
      o.threads > 0 ? o.threads : static_cast<int>(base.integer("parallel.threads"));
  Progress progress("synthesize", static_cast<double>(count), "tests", o.progress);
  int done = 0;
  // A stop signal ends the runs at their next progress report (their error, then ours).
  const auto stop_check = [](double, const IndentationResult&) {
    if (stop_signalled()) throw StopRequested("stopped");
  };
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::size_t k = 0; k < count; ++k) {
    Test& t = tests[k];
    try {  // nothing may escape an OpenMP region
      Config cfg = base;
      cfg.apply_override("aggregate.seed=" + std::to_string(t.seed));
      cfg.apply_override("parallel.threads=1");
      t.result = run_indentation(cfg, build_aggregate(cfg), stop_check);
    } catch (const std::exception& e) {
      t.error = e.what();
    }
#pragma omp critical
    progress.update(++done);
  }
  progress.finish();
  if (stop_signalled())
    throw StopRequested("aggfit synthesize: stopped after " + std::to_string(done) + " of " +
                        std::to_string(tests.size()) + " runs; nothing written");
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (Test& t : tests) {
    if (!t.error.empty())
      throw SimulationDiverged("aggregate seed " + std::to_string(t.seed) + ": " + t.error);
    t.file = base.text("synthetic.name") + "_" + std::to_string(t.seed) + ".txt";
    out.write_text(t.file, instrument_file(base, t));
    const IndentationResult& r = t.result;
    runs.push_back({{"file", t.file},
                    {"aggregate_seed", t.seed},
                    {"points", t.points},
                    {"contact_offset", t.contact_offset},
                    {"drift_rate", t.drift_rate},
                    {"h_max", r.max_displacement},
                    {"F_max", r.max_force},
                    {"E_el", r.energies.elastic},
                    {"E_pl", r.energies.plastic},
                    {"breakage_force", r.breakage.found ? nlohmann::ordered_json(r.breakage.force)
                                                        : nlohmann::ordered_json(nullptr)},
                    {"intact_bond_fraction", features_of(r).intact_fraction}});
  }
  out.write_text("config.resolved.yaml", base.to_yaml());
  nlohmann::ordered_json j;
  j["command"] = "synthesize";
  j["truth"] = {{"bond.strength_factor", base.number("bond.strength_factor")},
                {"bond.stiffness_factor", base.number("bond.stiffness_factor")},
                {"vdw.hamaker", base.number("vdw.hamaker")}};
  j["tests"] = runs;
  j["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (commit_with_summary(out, j, "summary.json", o.json)) {
    std::printf("aggfit synthesize: %zu tests in %.3g s\n", count, j["wall_seconds"].get<double>());
    for (const Test& t : tests)
      std::printf("  %s: %zu points, F_max %.4g uN, contact offset %.3g nm, drift %.3g nm/s\n",
                  t.file.c_str(), t.points, t.result.max_force * 1e6, t.contact_offset * 1e9,
                  t.drift_rate * 1e9);
    std::printf("  wrote %s/\n", o.output.c_str());
  }
  return 0;
}

}  // namespace aggfit::cli
