#include "app/summary.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "calibrate/mpi/cluster.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/provenance.hpp"
#include "engine/core/version.hpp"

namespace aggfit::cli {

namespace {
bool g_quiet = false;
}  // namespace

void set_quiet(bool quiet) { g_quiet = quiet; }

void stamp_provenance(nlohmann::ordered_json& j) {
  if (!j.contains("aggfit_version")) j["aggfit_version"] = version();
  if (!j.contains("config_hash") && !config_hash().empty()) j["config_hash"] = config_hash();
  if (!j.contains("date")) {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    j["date"] = text;
  }
}

std::string provenance_text(const nlohmann::ordered_json& j) {
  std::string out;
  auto add = [&](const char* key, const char* prefix) {
    if (j.is_object() && j.contains(key) && j[key].is_string())
      out += (out.empty() ? "" : " · ") + std::string(prefix) + j[key].get<std::string>();
  };
  add("aggfit_version", "aggfit ");
  add("config_hash", "config ");
  add("date", "");
  return out;
}

bool commit_with_summary(OutputDir& out, const nlohmann::ordered_json& summary,
                         const std::string& name, bool json) {
  nlohmann::ordered_json stamped = summary;
  stamp_provenance(stamped);
  const std::string text = stamped.dump(2) + "\n";
  out.write_text(name, text);
  out.commit();
  if (g_quiet) return false;
  if (json) std::cout << text;
  return !json;
}

void write_resolved_config(OutputDir& out, const Config& config) {
  out.write_text("config.resolved.yaml", "# " + provenance_line() + "\n" + config.to_yaml());
}

void refuse_if_every_worker_lost(const std::string& backend, long lost_workers,
                                 const std::string& journal) {
  const long workers = mpi::size() - 1;
  if (backend != "mpi" || workers < 1 || lost_workers < workers) return;
  throw SimulationDiverged("every MPI worker rank was lost (" + std::to_string(lost_workers) +
                           " of " + std::to_string(workers) +
                           "): the runs they had were not done; " + journal +
                           " keeps the runs that finished, and the same command resumes from it");
}

bool stopped_before_any_result(const char* command, const char* what, bool stopped,
                               const std::string& journal) {
  if (!stopped || std::filesystem::exists(journal)) return false;
  std::fprintf(stderr,
               "aggfit %s: stopped before any %s finished; no result written (the same command "
               "starts again)\n",
               command, what);
  return true;
}

void write_backend(nlohmann::ordered_json& summary, const std::string& backend, long lost_workers,
                   long lost_runs) {
  summary["backend"] = backend;
  if (backend == "mpi")
    summary["mpi"] = {
        {"ranks", mpi::size()}, {"lost_workers", lost_workers}, {"lost_runs", lost_runs}};
}

std::string mpi_ranks_text(const std::string& backend) {
  if (backend != "mpi") return "";
  return " of " + std::to_string(mpi::size() - 1) + " MPI worker ranks";
}

}  // namespace aggfit::cli
