#include "app/report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "app/html.hpp"
#include "app/summary.hpp"
#include "calibrate/core/journal.hpp"
#include "calibrate/core/target.hpp"
#include "calibrate/schema.hpp"
#include "engine/config/schema.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/output_dir.hpp"

namespace aggfit::cli {
namespace html {

namespace fs = std::filesystem;

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

std::string g(double v) {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

namespace {

std::string gnuplot_on_path() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t at = 0;
  while (at <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', at), dirs.size());
    const std::string dir = end > at ? dirs.substr(at, end - at) : ".";
    const std::string exe = dir + "/gnuplot";
    if (::access(exe.c_str(), X_OK) == 0) return exe;
    at = end + 1;
  }
  return "";
}

}  // namespace

bool have_gnuplot() { return !gnuplot_on_path().empty(); }

ScratchDir::ScratchDir() {
  std::string tmpl = (fs::temp_directory_path() / "aggfit_plots_XXXXXX").string();
  if (!::mkdtemp(tmpl.data()))
    throw IoError(tmpl + ": cannot make a scratch directory: " + std::strerror(errno));
  path_ = tmpl;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string plot(const fs::path& work, const std::string& name, const std::string& script) {
  const std::string exe = gnuplot_on_path();
  if (exe.empty()) return "";
  {
    std::ofstream gp(work / (name + ".gp"));
    gp << "set terminal svg size 720,420 dynamic noenhanced font 'sans,11'\nset output '" << name
       << ".svg'\n"
       << script << "\n";
    if (!gp) return "";
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, work.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const std::string err = name + ".err";
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::string arg0 = "gnuplot", arg1 = name + ".gp";
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return "";
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "";
  std::ifstream in(work / (name + ".svg"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const auto at = s.find("<svg");
  return at == std::string::npos ? "" : s.substr(at);
}

std::string block(const std::string& name, const std::vector<std::vector<double>>& columns) {
  std::ostringstream o;
  o << "$" << name << " << EOD\n";
  const std::size_t n = columns.empty() ? 0 : columns[0].size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double v = columns[c][i];
      o << (c ? " " : "") << (std::isfinite(v) ? g(v) : "NaN");
    }
    o << "\n";
  }
  o << "EOD\n";
  return o.str();
}

}  // namespace html

namespace {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using namespace html;

// summary.json as read: a value that is missing, null or of another type reads as NaN (a
// calibration writes null for what it could not estimate), never as an exception.
double number(const json& v) {
  return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
}
double number_at(const json& v, std::size_t i) {
  return v.is_array() && i < v.size() ? number(v[i]) : std::numeric_limits<double>::quiet_NaN();
}
std::string text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }
// An axis label for a config key: "bond.strength_factor [1]", "vdw.hamaker [J]".
std::string labelled(const std::string& path) {
  return path + " [" + si_unit_of(aggfit_schema(), path) + "]";
}

// Keeps of summary.json what has the layout the report reads (app/calibrate_command.cpp) and
// drops the rest, so that an edited, truncated or older summary still gives a report.
json sanitized(json s) {
  if (!s.is_object()) return json::object();
  auto keep_if = [&](const char* key, auto ok) {
    if (s.contains(key) && !ok(s[key])) s.erase(key);
  };
  auto objects_of = [](const json& v) {
    if (!v.is_object()) return false;
    for (const auto& [k, e] : v.items())
      if (!e.is_object()) return false;
    return true;
  };
  for (const char* key : {"aggfit_version", "config_hash", "date"})
    keep_if(key, [](const json& v) { return v.is_string(); });
  keep_if("parameters", objects_of);
  keep_if("profiles", objects_of);
  keep_if("flags", [](const json& v) { return v.is_array(); });
  keep_if("correlation", [](const json& v) { return v.is_array(); });
  keep_if("uncertainty", [](const json& v) { return v.is_string(); });
  keep_if("interval_method", [](const json& v) { return v.is_string(); });
  keep_if("posterior", [](const json& v) {
    if (!v.is_object() || !v.contains("on") || !v["on"].is_boolean()) return false;
    if (v.contains("evaluations") && !v["evaluations"].is_number()) return false;
    if (!v.contains("samples")) return true;
    if (!v["samples"].is_array()) return false;
    for (const auto& row : v["samples"])
      if (!row.is_array()) return false;
    return true;
  });
  return s;
}
}  // namespace

std::string build_report(const std::string& dir, const json* summary_in) {
  const fs::path d(dir);
  if (!fs::exists(d / "journal.h5"))
    throw DataFormatError(dir + ": no journal.h5 (not a calibration output directory)");
  std::vector<std::string> paths;
  const std::vector<JournalEntry> entries = Journal::read((d / "journal.h5").string(), &paths);
  const MeasuredTarget t = read_target_file((d / "target.h5").string());
  json summary;
  if (summary_in) {
    summary = *summary_in;
  } else if (fs::exists(d / "summary.json")) {
    std::ifstream in(d / "summary.json");
    summary = json::parse(in, nullptr, false);
    if (summary.is_discarded()) summary = json();
  }
  summary = sanitized(summary);
  // Best successful entry of the search (design, local, jacobian phases).
  const JournalEntry* best = nullptr;
  for (const auto& e : entries)
    if (e.evaluation.ok() && e.candidate.phase != "fresh-seed" && e.candidate.phase != "profile" &&
        e.candidate.phase != "seed" &&
        (best == nullptr || e.evaluation.objective < best->evaluation.objective))
      best = &e;

  const ScratchDir scratch;
  const fs::path& work = scratch.path();
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>aggfit calibration</title><style>"
       "body{font-family:sans-serif;max-width:980px;margin:2em auto;color:#222}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px "
       "8px;text-align:right}"
       "th{background:#f3f3f3}.flag{color:#a40}.note{color:#666}</style></head><body>";
  h << "<h1>aggfit calibration</h1><p class='note'>" << escape(provenance_text(summary))
    << "</p><p class='note'>" << escape(dir) << " — data: " << escape(t.source) << " ("
    << t.curves() << " curves, " << escape(t.normalization) << " normalization)</p>";

  h << "<h2>Parameters</h2><table><tr><th>parameter</th><th>value</th><th>std. error</th><th>95 % "
       "interval</th><th>posterior median</th><th>linearized 95 %</th></tr>";
  if (summary.contains("parameters")) {
    for (auto& [name, p] : summary["parameters"].items()) {
      auto val = [](const json& v) {
        return v.is_number() ? g(v.get<double>()) : std::string("–");
      };
      const json none;
      auto at = [&](const char* key) -> const json& { return p.contains(key) ? p[key] : none; };
      auto pair = [&](const char* key) {
        return g(number_at(at(key), 0)) + " … " + g(number_at(at(key), 1));
      };
      h << "<tr><td style='text-align:left'>" << escape(name) << "</td><td>" << val(at("value"))
        << "</td><td>" << val(at("std_error")) << "</td><td>" << pair("ci95") << "</td><td>"
        << val(at("posterior_median")) << "</td><td>"
        << (p.contains("ci95_linearized") ? pair("ci95_linearized") : std::string("–"))
        << "</td></tr>";
    }
  } else if (best) {
    for (std::size_t k = 0; k < paths.size(); ++k)
      h << "<tr><td style='text-align:left'>" << escape(paths[k]) << "</td><td>"
        << g(best->candidate.x[k])
        << "</td><td>–</td><td>– (calibration not finished: best so far)</td></tr>";
  }
  h << "</table>";
  if (summary.contains("objective"))
    h << "<p>Objective "
      << (summary["objective"].is_number() ? g(summary["objective"].get<double>()) : "–")
      << ", uncertainty " << escape(summary.value("uncertainty", std::string("none")))
      << "; intervals: " << escape(summary.value("interval_method", std::string("none")))
      << ".</p>";
  if (summary.contains("flags") && !summary["flags"].empty()) {
    h << "<h2>Identifiability and warnings</h2><ul>";
    for (const auto& f : summary["flags"]) h << "<li class='flag'>" << escape(text(f)) << "</li>";
    h << "</ul>";
  }
  if (summary.contains("correlation") && summary["correlation"].is_array() &&
      summary["correlation"].size() == paths.size() * paths.size() && !paths.empty()) {
    const std::size_t n = paths.size();
    h << "<h2>Correlation</h2><table><tr><th></th>";
    for (const auto& p : paths) h << "<th>" << escape(p) << "</th>";
    h << "</tr>";
    for (std::size_t i = 0; i < n; ++i) {
      h << "<tr><th>" << escape(paths[i]) << "</th>";
      for (std::size_t k = 0; k < n; ++k) {
        const double c = number_at(summary["correlation"], i * n + k);
        const int shade =
            std::isfinite(c) ? static_cast<int>(255 - 120 * std::min(1.0, std::fabs(c))) : 255;
        h << "<td style='background:rgb(255," << shade << "," << shade << ")'>" << g(c) << "</td>";
      }
      h << "</tr>";
    }
    h << "</table>";
  }

  const bool gp = have_gnuplot();
  if (!gp)
    h << "<p class='flag'>Plots need gnuplot (Debian: apt install gnuplot-nox); rerun aggfit "
         "report DIR.</p>";
  if (gp && best) {
    const std::size_t G = t.grid.size();
    std::vector<double> lo(G), hi(G), ulo(G), uhi(G), sim_l(G), sim_u(G);
    for (std::size_t i = 0; i < G; ++i) {
      const double sl = std::isfinite(t.loading_sd[i]) ? t.loading_sd[i] : 0.0;
      const double su = std::isfinite(t.unloading_sd[i]) ? t.unloading_sd[i] : 0.0;
      lo[i] = t.loading[i] - sl, hi[i] = t.loading[i] + sl;
      ulo[i] = t.unloading[i] - su, uhi[i] = t.unloading[i] + su;
      sim_l[i] = best->evaluation.curve[i];
      sim_u[i] = best->evaluation.curve[G + i];
    }
    // The normalized view the objective compares, and the same in physical units (h_ref in
    // nm, F_ref in µN: what the instrument measured).
    char labels[160];
    std::snprintf(labels, sizeof labels,
                  "set xlabel 'h / h_ref (h_ref = %.4g nm)'\nset ylabel 'F / F_ref (F_ref = %.4g "
                  "µN)'\n",
                  t.h_ref * 1e9, t.f_ref * 1e6);
    const auto scaled = [](std::vector<double> v, double k) {
      for (double& x : v) x *= k;
      return v;
    };
    const double hk = t.h_ref * 1e9, fk = t.f_ref * 1e6;
    const std::string curves_si =
        block("P", {scaled(t.grid, hk), scaled(t.loading, fk), scaled(lo, fk), scaled(hi, fk),
                    scaled(t.unloading, fk), scaled(ulo, fk), scaled(uhi, fk), scaled(sim_l, fk),
                    scaled(sim_u, fk)}) +
        "set xlabel 'h (nm)'\nset ylabel 'F (µN)'\nset key top left\n"
        "plot $P u 1:3:4 w filledcurves lc rgb '#c6dbef' t 'measured loading ± SD', "
        "$P u 1:6:7 w filledcurves lc rgb '#fdd0a2' t 'measured unloading ± SD', "
        "$P u 1:2 w l lw 2 lc rgb '#08519c' t 'measured mean (loading)', "
        "$P u 1:5 w l lw 2 lc rgb '#a63603' t 'measured mean (unloading)', "
        "$P u 1:8 w l lw 2 dt 2 lc rgb 'black' t 'best simulation', "
        "$P u 1:9 w l lw 2 dt 2 lc rgb 'black' notitle";
    const std::string s =
        block("M", {t.grid, t.loading, lo, hi, t.unloading, ulo, uhi, sim_l, sim_u}) + labels +
        "set key top left\n"
        "plot $M u 1:3:4 w filledcurves lc rgb '#c6dbef' t 'measured loading ± SD', "
        "$M u 1:6:7 w filledcurves lc rgb '#fdd0a2' t 'measured unloading ± SD', "
        "$M u 1:2 w l lw 2 lc rgb '#08519c' t 'measured mean (loading)', "
        "$M u 1:5 w l lw 2 lc rgb '#a63603' t 'measured mean (unloading)', "
        "$M u 1:8 w l lw 2 dt 2 lc rgb 'black' t 'best simulation', "
        "$M u 1:9 w l lw 2 dt 2 lc rgb 'black' notitle";
    h << "<h2>Measured and simulated curves</h2><p>Normalized as the objective compares them ("
      << escape(t.normalization) << " normalization): h_ref = " << g(t.h_ref * 1e9)
      << " nm, F_ref = " << g(t.f_ref * 1e6) << " µN.</p>" << plot(work, "curves", s)
      << "<h3>In physical units</h3>" << plot(work, "curves_si", curves_si);
  }
  if (gp && !entries.empty()) {
    std::vector<double> idx, obj, running, ks;
    std::map<std::string, std::size_t> left_out;  // journal entries not plotted, by phase
    std::size_t jacobian = 0;                     // plotted: the intervals' Jacobian steps
    std::vector<std::vector<double>> xs(paths.size());
    double r = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto& e = entries[i];
      // One-seed runs are parts of candidates, which are plotted whole.
      if (e.candidate.phase == "profile" || e.candidate.phase == "fresh-seed" ||
          e.candidate.phase == "seed") {
        ++left_out[e.candidate.phase];
        continue;
      }
      jacobian += e.candidate.phase == "jacobian" ? 1 : 0;
      idx.push_back(static_cast<double>(idx.size() + 1));
      const double f =
          e.evaluation.ok() ? e.evaluation.objective : std::numeric_limits<double>::quiet_NaN();
      obj.push_back(f);
      if (std::isfinite(f)) r = std::min(r, f);
      running.push_back(r);
      for (std::size_t k = 0; k < paths.size(); ++k) xs[k].push_back(e.candidate.x[k]);
      ks.push_back(static_cast<double>(e.candidate.seeds.size()));
    }
    const std::string s =
        block("H", {idx, obj, running}) +
        "set logscale y\nset xlabel 'evaluation (canonical order)'\nset ylabel 'objective'\n"
        "plot $H u 1:2 w p pt 7 ps 0.6 t 'candidate', $H u 1:3 w l lw 2 t 'best so far'";
    // The counts, so that they add up: the journal's entries = the points plotted + the rest.
    std::ostringstream counts;
    counts << idx.size() - jacobian << " candidates of the driver";
    if (jacobian > 0) counts << " and " << jacobian << " Jacobian steps at the optimum";
    counts << " plotted, of " << entries.size() << " journal entries";
    const std::pair<const char*, const char*> kinds[] = {
        {"profile", "profile points"},
        {"fresh-seed", "fresh-seed runs"},
        {"seed", "one-seed runs (parts of their candidates, plotted whole)"}};
    for (const auto& [phase, label] : kinds)
      if (left_out.count(phase)) counts << "; " << left_out[phase] << " " << label;
    h << "<h2>Objective over evaluations</h2><p class='note'>" << escape(counts.str()) << ".</p>"
      << plot(work, "history", s);
    // Adaptive seeds (MODEL.md §12a): how many aggregates each candidate got.
    if (!ks.empty() &&
        *std::min_element(ks.begin(), ks.end()) != *std::max_element(ks.begin(), ks.end())) {
      const std::string ks_plot = block("K", {idx, ks}) +
                                  "set xlabel 'evaluation (canonical order)'\nset ylabel "
                                  "'aggregate seeds'\nplot $K u 1:2 w p pt 7 ps 0.6 notitle";
      h << "<h3>Aggregate seeds per candidate (adaptive)</h3>" << plot(work, "seeds", ks_plot);
    }
    for (std::size_t k = 0; k < paths.size(); ++k) {
      const std::string ps = block("P", {idx, xs[k]}) +
                             "set logscale y\nset xlabel 'evaluation'\nset ylabel '" +
                             labelled(paths[k]) + "'\nplot $P u 1:2 w lp pt 7 ps 0.5 notitle";
      h << "<h3>" << escape(paths[k]) << " over evaluations</h3>"
        << plot(work, "param" + std::to_string(k), ps);
    }
  }
  // The posterior's corner plot: its samples for every pair of parameters, and each
  // parameter's marginal density (MODEL.md §12a).
  if (gp && summary.contains("posterior") && summary["posterior"].value("on", false) &&
      summary["posterior"].contains("samples") && !summary["posterior"]["samples"].empty()) {
    const json& smp = summary["posterior"]["samples"];
    const std::size_t n = paths.size();
    std::vector<std::vector<double>> cols(n);
    for (const auto& row : smp)
      for (std::size_t k = 0; k < n; ++k) cols[k].push_back(number_at(row, k));
    h << "<h2>Posterior (corner plot)</h2><p class='note'>" << smp.size()
      << " samples of the posterior on the surrogate; "
      << summary["posterior"].value("evaluations", 0) << " evaluations behind it.</p>";
    auto positive = [](const std::vector<double>& v) {
      return !v.empty() && *std::min_element(v.begin(), v.end()) > 0;
    };
    for (std::size_t a = 0; a < n; ++a) {
      const std::string la = positive(cols[a]) ? "set logscale x\n" : "";
      const std::string m = block("S", {cols[a]}) + la + "set xlabel '" + labelled(paths[a]) +
                            "'\nset ylabel 'density'\nplot $S u 1:(1.0) smooth "
                            "kdensity w l lw 2 notitle";
      h << "<h3>" << escape(paths[a]) << "</h3>" << plot(work, "marginal" + std::to_string(a), m);
      for (std::size_t b = a + 1; b < n; ++b) {
        const std::string lb = positive(cols[b]) ? "set logscale y\n" : "";
        const std::string c = block("S", {cols[a], cols[b]}) + la + lb + "set xlabel '" +
                              labelled(paths[a]) + "'\nset ylabel '" + labelled(paths[b]) +
                              "'\nplot $S u 1:2 w p pt 7 ps 0.3 notitle";
        h << "<h3>" << escape(paths[a]) << " against " << escape(paths[b]) << "</h3>"
          << plot(work, "corner" + std::to_string(a) + "_" + std::to_string(b), c);
      }
    }
  }
  if (gp && summary.contains("profiles")) {
    int k = 0;
    for (auto& [name, p] : summary["profiles"].items()) {
      std::vector<double> x, f;
      const std::size_t count = p.contains("x") && p["x"].is_array() ? p["x"].size() : 0;
      for (std::size_t i = 0; i < count; ++i) {
        x.push_back(number_at(p["x"], i));
        f.push_back(p.contains("objective") ? number_at(p["objective"], i)
                                            : std::numeric_limits<double>::quiet_NaN());
      }
      if (x.empty()) continue;
      // The optimum on its profile, and its 95 % interval as dashed lines.
      std::string marks, optimum;
      if (summary.contains("parameters") && summary["parameters"].contains(name)) {
        const json& e = summary["parameters"][name];
        const double v = e.contains("value") ? number(e["value"]) : std::nan("");
        const double fo =
            summary.contains("objective") ? number(summary["objective"]) : std::nan("");
        if (std::isfinite(v) && std::isfinite(fo) && fo > 0) optimum = block("O", {{v}, {fo}});
        if (e.contains("ci95") && e["ci95"].is_array())
          for (std::size_t i = 0; i < e["ci95"].size(); ++i) {
            const double c = number_at(e["ci95"], i);
            if (std::isfinite(c) && c > 0)
              marks += "set arrow from " + g(c) + ", graph 0 to " + g(c) +
                       ", graph 1 nohead dt 2 lc rgb '#888888'\n";
          }
      }
      const std::string s =
          block("F", {x, f}) + optimum + marks + "set logscale xy\nset xlabel '" + labelled(name) +
          "'\nset ylabel 'objective'\nplot $F u 1:2 w lp pt 7 t 'profile'" +
          (optimum.empty() ? "" : ", $O u 1:2 w p pt 3 ps 2.5 lw 2 lc rgb '#d62728' t 'optimum'") +
          (marks.empty() ? "" : ", NaN dt 2 lc rgb '#888888' t '95 % interval'");
      h << "<h3>Profile through the optimum: " << escape(name) << "</h3>"
        << plot(work, "profile" + std::to_string(k++), s);
    }
  }
  h << "<h2>Run</h2><table>";
  auto row = [&](const std::string& k, const std::string& v) {
    h << "<tr><td style='text-align:left'>" << escape(k) << "</td><td style='text-align:left'>"
      << escape(v) << "</td></tr>";
  };
  row("journal entries", std::to_string(entries.size()));
  for (const char* key :
       {"driver", "termination", "evaluations", "simulated", "cache_hits", "resumed", "failed",
        "wall_seconds", "threads", "aggregate_seeds", "fresh_seeds"})
    if (summary.contains(key)) row(key, text(summary[key]));
  h << "</table><p class='note'>Regenerate with: aggfit report " << escape(dir)
    << "</p></body></html>\n";
  return h.str();
}

// A sweep's summary.json (its command is "sweep"), parsed; null for any other directory.
json sweep_summary(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "summary.json");
  if (!in) return nullptr;
  json j = json::parse(in, nullptr, false);
  const bool sweep = !j.is_discarded() && j.is_object() && j.contains("command") &&
                     j["command"].is_string() && j["command"].get<std::string>() == "sweep";
  return sweep ? j : json(nullptr);
}

int run_report(const std::string& dir, bool json) {
  const nlohmann::ordered_json sweep = sweep_summary(dir);
  const std::string html = sweep.is_null() ? build_report(dir) : build_sweep_report(dir, sweep);
  OutputDir out(dir, OutputDir::Lock::kNone);  // beside a running calibration
  out.write_text("report.html", html);
  out.commit();
  if (json)
    std::printf("%s\n",
                nlohmann::ordered_json{
                    {"command", "report"}, {"directory", dir}, {"outputs", {"report.html"}}}
                    .dump(2)
                    .c_str());
  else
    std::printf("aggfit report: wrote %s/report.html\n", dir.c_str());
  return 0;
}

}  // namespace aggfit::cli
