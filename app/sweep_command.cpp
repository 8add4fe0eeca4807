// aggfit sweep CONFIG -o DIR: a sensitivity study (MODEL.md §13). DIR/journal.h5 as runs finish
// (resume, extend); then summary.json, sweep.h5, table.csv, table.md, report.html and
// config.resolved.yaml at once.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/commands.hpp"
#include "app/config_loading.hpp"
#include "app/html.hpp"
#include "app/progress.hpp"
#include "app/report.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "calibrate/experiment/text_file.hpp"
#include "calibrate/mpi/cluster.hpp"
#include "calibrate/schema.hpp"
#include "calibrate/sweep/sweep.hpp"
#include "engine/config/schema.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/provenance.hpp"
#include "engine/io/hdf5_file.hpp"
#include "engine/io/output_dir.hpp"

namespace aggfit::cli {
namespace {

nlohmann::ordered_json num(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::string f3(double v) {
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::string table_md(const SweepResult& r) {
  std::ostringstream o;
  std::string current;
  for (const Table2Row& row : r.table) {
    if (row.path != current) {
      current = row.path;
      o << "\n### " << row.path << "\n\n| " << row.path
        << " | Ep/Ep,ref | Eel/Eel,ref | Ep/Eel | Fbreakage/Fmax,ref | n/n0 "
           "|\n|---|---|---|---|---|---|\n";
    }
    o << "| " << f3(row.value) << (row.reference ? " (ref)" : "") << " | " << f3(row.ep_ratio)
      << " | " << f3(row.eel_ratio) << " | " << f3(row.ep_over_eel) << " | "
      << (row.breakage ? f3(row.breakage_over_fmax_ref) : std::string("no breakage")) << " | "
      << f3(row.intact) << " |\n";
  }
  return o.str();
}

// The Table 2 layout as HTML tables, one per swept parameter (table.md's rows).
std::string table_html(const SweepResult& r) {
  using html::escape;
  std::ostringstream o;
  std::string current;
  for (const Table2Row& row : r.table) {
    if (row.path != current) {
      if (!current.empty()) o << "</table>";
      current = row.path;
      o << "<h3>" << escape(row.path) << "</h3><table><tr><th>" << escape(row.path)
        << "</th><th>E<sub>p</sub>/E<sub>p,ref</sub></th><th>E<sub>el</sub>/E<sub>el,ref</sub>"
           "</th><th>E<sub>p</sub>/E<sub>el</sub></th><th>F<sub>breakage</sub>/F<sub>max,ref</sub>"
           "</th><th>n/n<sub>0</sub></th></tr>";
    }
    o << "<tr><td>" << f3(row.value) << (row.reference ? " (ref)" : "") << "</td><td>"
      << f3(row.ep_ratio) << "</td><td>" << f3(row.eel_ratio) << "</td><td>" << f3(row.ep_over_eel)
      << "</td><td>" << (row.breakage ? f3(row.breakage_over_fmax_ref) : std::string("no breakage"))
      << "</td><td>" << f3(row.intact) << "</td></tr>";
  }
  if (!current.empty()) o << "</table>";
  return o.str();
}

// An output's unit for axis labels ("N", "J", "1").
std::string feature_unit(const std::string& name) {
  for (std::size_t k = 0; k < kFeatureCount; ++k)
    if (name == kFeatureNames[k]) return kFeatureUnits[k];
  return "1";
}

std::string table_csv(const SweepResult& r) {
  std::ostringstream o;
  o.precision(10);
  // A provenance comment, then every column with its unit (pandas: read_csv(f, comment="#")).
  o << "# " << provenance_line() << ": one row per run (sweep.h5 /x, /outputs)\n";
  for (const auto& p : r.parameters)
    o << p.path << " [" << si_unit_of(engine_schema(), p.path) << "],";
  for (std::size_t k = 0; k < kFeatureCount; ++k)
    o << kFeatureNames[k] << " [" << kFeatureUnits[k] << "],";
  o << "status\n";
  for (const SweepRun& run : r.runs) {
    for (double x : run.candidate.x) o << x << ",";
    for (std::size_t k = 0; k < kFeatureCount; ++k) {
      const double v = run.evaluation.ok() ? run.evaluation.features[k] : std::nan("");
      if (std::isfinite(v))
        o << v;
      else
        o << "nan";  // no breakage, or a failed run (see status): the files' one sentinel
      o << ",";
    }
    o << "\"" << run.evaluation.status_text() << "\"\n";
  }
  return o.str();
}

std::string report(const SweepResult& r, const std::string& md, const std::string& provenance) {
  using namespace html;
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>aggfit sweep</title><style>"
       "body{font-family:sans-serif;max-width:980px;margin:2em auto;color:#222}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px "
       "7px;text-align:right}"
       "pre{background:#f6f6f6;padding:1em}</style></head><body><h1>aggfit sweep: "
    << escape(r.design) << "</h1><p>" << escape(provenance) << "</p><p>" << r.runs.size()
    << " runs (" << r.simulated << " simulated, " << r.cache_hits - r.resumed << " repeated, "
    << r.resumed << " from an earlier run's journal), " << g(r.wall_seconds) << " s on "
    << r.threads << " threads.</p>";
  if (!md.empty())
    h << "<h2>Table 2 layout</h2><p>Ratios to the reference row; the same rows as table.md.</p>"
      << table_html(r);
  const bool gp = have_gnuplot();
  if (!gp) h << "<p>Plots need gnuplot (apt install gnuplot-nox); the tables are complete.</p>";
  const ScratchDir scratch;
  const std::filesystem::path& work = scratch.path();
  int plot_id = 0;
  if (gp) {
    for (std::size_t k = 0; k < r.parameters.size(); ++k) {
      const SweepParameter& p = r.parameters[k];
      for (const std::string& o : r.outputs) {
        std::vector<double> x, y;
        std::size_t no_breakage = 0, failed = 0;
        for (const SweepRun& run : r.runs) {
          if (r.design == "one-at-a-time" && run.parameter != static_cast<int>(k)) continue;
          const double v = output_value(run.evaluation, o);
          // Not a point at 0: a run without breakage has no breakage force, a failed run no
          // value; the heading counts them.
          if (!std::isfinite(v)) {
            ++(run.evaluation.ok() ? no_breakage : failed);
            continue;
          }
          x.push_back(run.candidate.x[k]);
          y.push_back(v);
        }
        if (x.empty()) {
          h << "<h3>" << escape(o) << " against " << escape(p.path) << "</h3><p>No run has a "
            << escape(o) << (no_breakage > 0 ? " (no breakage in any run)" : "") << ".</p>";
          continue;
        }
        double lo = 1e300, hi = 0;
        for (double v : x) lo = std::min(lo, v), hi = std::max(hi, v);
        const bool logx = lo > 0 && hi / lo > 20;
        double ylo = 1e300, yhi = 0;
        for (double v : y)
          if (std::isfinite(v)) ylo = std::min(ylo, v), yhi = std::max(yhi, v);
        const bool logy = ylo > 0 && yhi / ylo > 100;
        const std::string s = block("D", {x, y}) + (logx ? "set logscale x\n" : "") +
                              (logy ? "set logscale y\n" : "") + "set xlabel '" + p.path + " [" +
                              si_unit_of(engine_schema(), p.path) + "]'\nset ylabel '" + o + " [" +
                              feature_unit(o) + "]'\nplot $D u 1:2 w p pt 7 notitle";
        std::string note;
        if (no_breakage > 0)
          note += std::to_string(no_breakage) + (no_breakage == 1 ? " run" : " runs") +
                  " without breakage";
        if (failed > 0) note += (note.empty() ? "" : ", ") + std::to_string(failed) + " failed";
        h << "<h3>" << escape(o) << " against " << escape(p.path) << "</h3>"
          << (note.empty() ? "" : "<p>Not shown: " + note + ".</p>")
          << plot(work, "p" + std::to_string(plot_id++), s);
      }
    }
    if (r.design == "one-at-a-time" && !r.runs.empty()) {
      const std::size_t G = r.runs[0].evaluation.curve.size() / 2;
      for (std::size_t k = 0; k < r.parameters.size(); ++k) {
        std::ostringstream s;
        std::string cmd = "plot ";
        int c = 0;
        double fmax = 0;
        for (const SweepRun& run : r.runs)
          if (run.parameter == static_cast<int>(k) && run.evaluation.ok())
            for (double v : run.evaluation.curve)
              if (v > 0) fmax = std::max(fmax, v * 1e6);
        // On the log axis a force at or below its floor (0 where a broken aggregate lost
        // contact) is drawn on the floor, so that a curve does not break off there.
        const double floor = fmax * 1e-4;
        for (const SweepRun& run : r.runs) {
          if (run.parameter != static_cast<int>(k) || !run.evaluation.ok()) continue;
          std::vector<double> hh, ff;
          for (std::size_t i = 0; i < G; ++i)
            hh.push_back(static_cast<double>(i) / static_cast<double>(G - 1)),
                ff.push_back(std::max(run.evaluation.curve[i] * 1e6, floor));
          for (std::size_t i = G; i-- > 0;)
            hh.push_back(static_cast<double>(i) / static_cast<double>(G - 1)),
                ff.push_back(std::max(run.evaluation.curve[G + i] * 1e6, floor));
          s << block("C" + std::to_string(c), {hh, ff});
          cmd += std::string(c ? ", " : "") + "$C" + std::to_string(c) +
                 " u 1:2 w l lw 2 lc palette frac " + std::to_string(c) + "/NCURVES t '" +
                 f3(run.candidate.x[k]) + "'";
          ++c;
        }
        if (c == 0) continue;
        // Forces of strong and weak bonds differ by decades: a log axis shows both.
        std::string text = cmd;
        const std::string den = "/NCURVES";
        for (std::size_t at = text.find(den); at != std::string::npos; at = text.find(den, at))
          text.replace(at, den.size(), "/" + std::to_string(std::max(1, c - 1)) + ".0");
        s << "set xlabel 'h / h_max'\nset ylabel 'F / uN'\nset key outside right\nunset colorbox\n"
          << "set palette defined (0 '#08306b', 0.5 '#41ab5d', 1 '#e6550d')\n"
          << "set logscale y\nset yrange [" << floor << ":" << fmax * 2 << "]\n"
          << text;
        h << "<h3>Force–displacement curves, " << escape(r.parameters[k].path) << " swept</h3>"
          << plot(work, "c" + std::to_string(k), s.str());
      }
    }
    for (std::size_t o = 0; o < r.morris.size(); ++o) {
      std::ostringstream s;
      std::string cmd = "plot ";
      for (std::size_t k = 0; k < r.parameters.size(); ++k) {
        s << block("M" + std::to_string(k), {{r.morris[o].mu_star[k]}, {r.morris[o].sigma[k]}});
        cmd += std::string(k ? ", " : "") + "$M" + std::to_string(k) +
               " u 1:2 w p pt 7 ps 1.5 t '" + r.parameters[k].path + "'";
      }
      // Elementary effects are the output's change over a unit-box step of an input.
      const std::string unit = feature_unit(r.outputs[o]);
      s << "set xlabel 'mu* [" << unit << " per unit-box step]'\nset ylabel 'sigma [" << unit
        << " per unit-box step]'\nset key outside right\n"
        << cmd;
      h << "<h3>Morris: " << escape(r.outputs[o]) << "</h3>"
        << plot(work, "m" + std::to_string(o), s.str());
    }
    for (std::size_t o = 0; o < r.sobol.size(); ++o) {
      const SobolIndices& si = r.sobol[o];
      std::vector<double> idx, f, fl, fh, t, tl, th;
      for (std::size_t k = 0; k < r.parameters.size(); ++k) {
        idx.push_back(static_cast<double>(k));
        f.push_back(si.first[k]), fl.push_back(si.first_low[k]), fh.push_back(si.first_high[k]);
        t.push_back(si.total[k]), tl.push_back(si.total_low[k]), th.push_back(si.total_high[k]);
      }
      std::string xt = "set xtics (";
      for (std::size_t k = 0; k < r.parameters.size(); ++k)
        xt += std::string(k ? ", " : "") + "'" + r.parameters[k].path + "' " + std::to_string(k);
      xt += ")\n";
      const std::string s =
          block("S", {idx, f, fl, fh, t, tl, th}) + xt +
          "set style fill solid 0.6\nset boxwidth 0.35\nset yrange [-0.1:1.1]\nset ylabel 'index'\n"
          "plot $S u ($1-0.2):2 w boxes t 'first order', $S u ($1-0.2):2:3:4 w yerrorbars lc rgb "
          "'black' notitle, "
          "$S u ($1+0.2):5 w boxes t 'total', $S u ($1+0.2):5:6:7 w yerrorbars lc rgb 'black' "
          "notitle";
      h << "<h3>Sobol indices: " << escape(r.outputs[o]) << "</h3>"
        << plot(work, "s" + std::to_string(o), s);
    }
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace

int run_sweep(const CommonOptions& o) {
  auto threads_of = [&](const Config& c) {
    return o.threads > 0 ? o.threads : static_cast<int>(c.integer("sweep.threads"));
  };
  if (mpi::is_worker())  // the same study, runs from rank 0, nothing written
    return mpi::serve([&] {
      const Config c = load_config(o);
      auto sweep = std::make_shared<const Sweep>(c, "", threads_of(c));
      return mpi::WorkerStudy{sweep, &sweep->objective(), sweep->threads()};
    });
  const Config config = load_config(o);
  OutputDir out(o.output, lock_mode(o.wait));
  const std::string journal = (std::filesystem::path(o.output) / "journal.h5").string();
  Sweep sweep(config, journal, threads_of(config), StopSignals::flag(),
              mpi::backend({o.worker_timeout}));
  std::fprintf(stderr, "aggfit sweep: %s design, %zu runs\n", config.text("sweep.design").c_str(),
               sweep.run_count());
  sweep.set_abandon_flag(StopSignals::abandon_flag());
  std::optional<StopSignals> stop_signals(std::in_place, study_stop_mode());
  Progress progress("sweep", static_cast<double>(sweep.run_count()), "runs", o.progress);
  const SweepResult r =
      sweep.run([&](long done, std::size_t) { progress.update(static_cast<double>(done)); });
  progress.finish();
  stop_signals.reset();
  refuse_if_every_worker_lost(r.backend, r.lost_workers, journal);
  if (stopped_before_any_result("sweep", "run", r.stopped, journal)) return 130;

  const std::string md = table_md(r);
  {
    Hdf5File h5(out.stage("sweep.h5"), Hdf5File::Mode::kCreate);
    h5.write_attribute("/", "design", r.design);
    std::string paths, feats;
    for (const auto& p : r.parameters) paths += p.path + "\n";
    for (const char* f : kFeatureNames) feats += std::string(f) + "\n";
    h5.write_attribute("/", "parameters", paths);
    h5.write_attribute("/", "outputs", feats);
    std::vector<double> x, y, curves;
    std::vector<std::int64_t> ok;
    // A failed run has no curve: its row is NaN, as wide as the others' (none: no /curves).
    std::size_t width = 0;
    for (const SweepRun& run : r.runs)
      if (run.evaluation.ok()) width = std::max(width, run.evaluation.curve.size());
    for (const SweepRun& run : r.runs) {
      x.insert(x.end(), run.candidate.x.begin(), run.candidate.x.end());
      for (std::size_t k = 0; k < kFeatureCount; ++k)
        y.push_back(run.evaluation.ok() ? run.evaluation.features[k] : std::nan(""));
      const std::vector<double>& c = run.evaluation.curve;
      if (run.evaluation.ok() && c.size() == width)
        curves.insert(curves.end(), c.begin(), c.end());
      else
        curves.insert(curves.end(), width, std::nan(""));
      ok.push_back(run.evaluation.ok());
    }
    std::vector<std::string> parameter_paths;
    for (const SweepParameter& p : r.parameters) parameter_paths.push_back(p.path);
    h5.write("/x", x, r.parameters.size(), si_units_of(engine_schema(), parameter_paths));
    h5.write("/outputs", y, kFeatureCount, feature_units());
    if (width > 0) h5.write("/curves", curves, width, "N (loading then unloading on h/h_max)");
    h5.write("/ok", ok);
    h5.close();
  }
  out.write_text("table.csv", table_csv(r));
  // Markdown with the provenance as an HTML comment (invisible where it is rendered).
  out.write_text("table.md",
                 "<!-- " + provenance_line() + " -->\n" +
                     (md.empty() ? "(no one-at-a-time table for design " + r.design + ")\n" : md));
  write_resolved_config(out, config);
  nlohmann::ordered_json j;
  j["command"] = "sweep";
  j["design"] = r.design;
  j["runs"] = r.runs.size();
  j["simulated"] = r.simulated;
  j["cache_hits"] = r.cache_hits;
  j["resumed"] = r.resumed;
  j["failed"] = r.failed;
  j["wall_seconds"] = r.wall_seconds;
  j["threads"] = r.threads;
  write_backend(j, r.backend, r.lost_workers, r.lost_runs);
  j["stopped"] = r.stopped;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const SweepRun& run : r.runs) {
    nlohmann::ordered_json x = nlohmann::ordered_json::object(),
                           f = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < r.parameters.size(); ++k)
      x[r.parameters[k].path] = run.candidate.x[k];
    for (std::size_t k = 0; k < kFeatureCount; ++k)
      f[kFeatureNames[k]] = num(run.evaluation.ok() ? run.evaluation.features[k] : std::nan(""));
    runs.push_back({{"parameters", x},
                    {"parameter", run.parameter},
                    {"outputs", f},
                    {"status", run.evaluation.status_text()}});
  }
  j["results"] = runs;
  if (!r.table.empty()) {
    nlohmann::ordered_json t = nlohmann::ordered_json::array();
    for (const Table2Row& row : r.table)
      t.push_back({{"parameter", row.path},
                   {"value", row.value},
                   {"reference", row.reference},
                   {"Ep_over_Ep_ref", num(row.ep_ratio)},
                   {"Eel_over_Eel_ref", num(row.eel_ratio)},
                   {"Ep_over_Eel", num(row.ep_over_eel)},
                   {"Fbreakage_over_Fmax_ref", row.breakage ? num(row.breakage_over_fmax_ref)
                                                            : nlohmann::ordered_json(nullptr)},
                   {"n_over_n0", num(row.intact)}});
    j["table2"] = t;
  }
  auto indices = [&](const std::vector<double>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < r.parameters.size(); ++k) a[r.parameters[k].path] = num(v[k]);
    return a;
  };
  for (std::size_t q = 0; q < r.morris.size(); ++q)
    j["morris"][r.outputs[q]] = {{"mu_star", indices(r.morris[q].mu_star)},
                                 {"sigma", indices(r.morris[q].sigma)}};
  for (std::size_t q = 0; q < r.sobol.size(); ++q)
    j["sobol"][r.outputs[q]] = {{"first", indices(r.sobol[q].first)},
                                {"first_low", indices(r.sobol[q].first_low)},
                                {"first_high", indices(r.sobol[q].first_high)},
                                {"total", indices(r.sobol[q].total)},
                                {"total_low", indices(r.sobol[q].total_low)},
                                {"total_high", indices(r.sobol[q].total_high)}};
  j["outputs"] = {"summary.json", "sweep.h5", "table.csv", "table.md", "report.html", "journal.h5"};
  stamp_provenance(j);  // the report shows it; the summary written below is the same
  out.write_text("report.html", report(r, md, provenance_text(j)));
  if (commit_with_summary(out, j, "summary.json", o.json)) {
    std::printf(
        "aggfit sweep: %s, %zu runs (%ld simulated, %ld repeated, %ld from an earlier run's "
        "journal, %ld failed), %.3g s on %d threads%s\n",
        r.design.c_str(), r.runs.size(), r.simulated, r.cache_hits - r.resumed, r.resumed, r.failed,
        r.wall_seconds, r.threads, mpi_ranks_text(r.backend).c_str());
    if (!md.empty()) std::printf("%s\n", md.c_str());
    std::printf("  wrote %s/{summary.json, sweep.h5, table.csv, table.md, report.html}\n",
                o.output.c_str());
    // MODEL.md §8: each run begins from an aggregate at rest; say where one did not.
    std::size_t unconverged = 0;
    for (const SweepRun& run : r.runs)
      unconverged += run.evaluation.ok() && run.evaluation.features[kUnconvergedStarts] > 0;
    if (unconverged > 0)
      std::fprintf(stderr,
                   "aggfit sweep: warning: %zu runs began from an equilibrated start that stopped "
                   "at indentation.equilibrate.max_steps still moving (unconverged_starts in "
                   "table.csv; docs/quasi-static.md)\n",
                   unconverged);
  }
  return r.stopped ? 130 : 0;
}

namespace {

// A finished sweep as its files keep it: `j` its summary.json, and sweep.h5 and
// config.resolved.yaml in `d`.
SweepResult sweep_result_from_files(const std::filesystem::path& d,
                                    const nlohmann::ordered_json& j) {
  using json = nlohmann::ordered_json;
  if (!j.is_object() || j.value("command", "") != "sweep" || !j.contains("results") ||
      !j["results"].is_array())
    throw DataFormatError((d / "summary.json").string() + ": not a finished sweep's summary");
  auto number = [](const json& v) {
    return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  SweepResult r;
  r.design = j.value("design", "");
  r.simulated = j.value("simulated", 0L);
  r.cache_hits = j.value("cache_hits", 0L);
  r.resumed = j.value("resumed", 0L);
  r.failed = j.value("failed", 0L);
  r.wall_seconds = number(j.value("wall_seconds", json()));
  r.threads = j.value("threads", 1);
  // The outputs plotted are the sweep's config's (config.resolved.yaml beside the summary).
  const Config c = Config::from_file((d / "config.resolved.yaml").string(), aggfit_schema());
  for (std::string_view field : split_fields(c.text("sweep.outputs"), ','))
    if (!field.empty()) r.outputs.emplace_back(field);
  std::vector<double> curves;
  std::size_t width = 0;
  {
    Hdf5File h5((d / "sweep.h5").string(), Hdf5File::Mode::kRead);
    if (h5.exists("/curves")) curves = h5.read_doubles("/curves", &width);
  }
  const json& results = j["results"];
  for (std::size_t i = 0; i < results.size(); ++i) {
    const json& row = results[i];
    SweepRun run;
    if (row.contains("parameters") && row["parameters"].is_object())
      for (const auto& [path, value] : row["parameters"].items()) {
        if (i == 0) r.parameters.push_back(SweepParameter{path, {}, 0, 0, true, 0});
        run.candidate.x.push_back(number(value));
      }
    if (run.candidate.x.size() != r.parameters.size())
      throw DataFormatError((d / "summary.json").string() + ": results[" + std::to_string(i) +
                            "] has other parameters than results[0]");
    run.parameter = row.value("parameter", -1);
    std::string reason;
    const RunStatus status = parse_status_text(row.value("status", ""), &reason);
    run.evaluation.set_status(status, reason);
    if (run.evaluation.ok()) {
      run.evaluation.features.clear();
      for (const char* name : kFeatureNames)
        run.evaluation.features.push_back(
            row.contains("outputs") ? number(row["outputs"].value(name, json())) : std::nan(""));
      if (width > 0 && (i + 1) * width <= curves.size())
        run.evaluation.curve.assign(curves.begin() + static_cast<long>(i * width),
                                    curves.begin() + static_cast<long>((i + 1) * width));
    }
    r.runs.push_back(std::move(run));
  }
  if (j.contains("table2") && j["table2"].is_array())
    for (const json& t : j["table2"]) {
      Table2Row row;
      row.path = t.value("parameter", "");
      row.value = number(t.value("value", json()));
      row.reference = t.value("reference", false);
      row.ep_ratio = number(t.value("Ep_over_Ep_ref", json()));
      row.eel_ratio = number(t.value("Eel_over_Eel_ref", json()));
      row.ep_over_eel = number(t.value("Ep_over_Eel", json()));
      row.intact = number(t.value("n_over_n0", json()));
      const json& b = t.value("Fbreakage_over_Fmax_ref", json());
      row.breakage = b.is_number();
      row.breakage_over_fmax_ref = row.breakage ? b.get<double>() : 0.0;
      r.table.push_back(row);
    }
  auto indices = [&](const json& v) {
    std::vector<double> x;
    if (v.is_array())
      for (const json& e : v) x.push_back(number(e));
    return x;
  };
  for (const std::string& o : r.outputs) {
    if (j.contains("morris") && j["morris"].contains(o)) {
      MorrisIndices m;
      m.mu_star = indices(j["morris"][o].value("mu_star", json()));
      m.sigma = indices(j["morris"][o].value("sigma", json()));
      r.morris.push_back(m);
    }
    if (j.contains("sobol") && j["sobol"].contains(o)) {
      const json& q = j["sobol"][o];
      SobolIndices si;
      si.first = indices(q.value("first", json()));
      si.first_low = indices(q.value("first_low", json()));
      si.first_high = indices(q.value("first_high", json()));
      si.total = indices(q.value("total", json()));
      si.total_low = indices(q.value("total_low", json()));
      si.total_high = indices(q.value("total_high", json()));
      r.sobol.push_back(si);
    }
  }
  return r;
}

}  // namespace

std::string build_sweep_report(const std::string& dir, const nlohmann::ordered_json& summary) {
  const std::filesystem::path d(dir);
  try {
    const SweepResult r = sweep_result_from_files(d, summary);
    return report(r, r.table.empty() ? "" : table_md(r), provenance_text(summary));
  } catch (const nlohmann::json::exception& e) {  // a value of another type than written
    throw DataFormatError((d / "summary.json").string() + ": not a sweep's summary (" + e.what() +
                          ")");
  }
}

}  // namespace aggfit::cli
