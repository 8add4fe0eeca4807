#include "app/summary.hpp"

#include <iostream>

#include "calibrate/mpi/cluster.hpp"
#include "engine/config/config.hpp"
#include "engine/core/provenance.hpp"
#include "engine/core/version.hpp"

namespace aggfit::cli {

namespace {
bool g_quiet = false;
}  // namespace

void set_quiet(bool quiet) { g_quiet = quiet; }

bool commit_with_summary(OutputDir& out, const nlohmann::ordered_json& summary,
                         const std::string& name, bool json) {
  nlohmann::ordered_json stamped = summary;
  if (!stamped.contains("aggfit_version")) stamped["aggfit_version"] = version();
  if (!stamped.contains("config_hash") && !config_hash().empty())
    stamped["config_hash"] = config_hash();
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
