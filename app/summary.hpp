// The last act of every command: write the summary JSON into the output directory, make all
// staged files appear at once, and with --json print the summary on stdout.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/io/output_dir.hpp"

namespace aggfit {
struct IndentationResult;
class Config;
}  // namespace aggfit

namespace aggfit::cli {

// Writes `summary` as `name` in `out`, commits `out` and, when `json`, prints it. Returns true
// when the caller should print its text summary instead (no --json, not quiet).
bool commit_with_summary(OutputDir& out, const nlohmann::ordered_json& summary,
                         const std::string& name, bool json);

// What made a summary: `aggfit_version`, `config_hash` and `date` (UTC, ISO 8601, when the
// command finished), each added where missing. commit_with_summary stamps every summary; a
// command that shows the summary's provenance before committing (a report) stamps it first.
void stamp_provenance(nlohmann::ordered_json& summary);
// "aggfit 0.1.0 (git …) · config 0123… · 2026-12-22T05:40:00Z" from a stamped summary's fields.
std::string provenance_text(const nlohmann::ordered_json& summary);

// config.resolved.yaml: `config` as YAML under a comment line with the aggfit version and the
// config hash (engine/core/provenance.hpp); the file loads as a config again.
void write_resolved_config(OutputDir& out, const Config& config);

// Quiet: commands print no summary on stdout, text or JSON (the Python module; its caller
// gets the summary as a value). Process-wide, off by default.
void set_quiet(bool quiet);

// summary.json of `aggfit indent`: features, energies, quasi-static checks, the ledger.
nlohmann::ordered_json indentation_summary(const IndentationResult& r, const Config& c,
                                           double wall_seconds);

// A study under MPI that lost every worker rank has not run what it was asked (a worker is
// declared lost only when a run it had does not come back, so that run is still to do): it ends
// with SimulationDiverged (exit code 4) instead of writing a summary of failed runs; `journal`
// keeps what finished, and running the command again resumes from it.
void refuse_if_every_worker_lost(const std::string& backend, long lost_workers,
                                 const std::string& journal);

// A study stopped before any run finished has nothing to summarize (`journal` was never
// written): says so on stderr ("aggfit COMMAND: stopped before any WHAT finished") and is true,
// so the command returns 130 without writing a result.
bool stopped_before_any_result(const char* command, const char* what, bool stopped,
                               const std::string& journal);

// For a study's one-line summary: "" with the OpenMP backend, " of K MPI worker ranks" with MPI.
std::string mpi_ranks_text(const std::string& backend);
// A study's backend in its summary: "backend", and with MPI an "mpi" block (ranks, lost
// workers, lost runs).
void write_backend(nlohmann::ordered_json& summary, const std::string& backend, long lost_workers,
                   long lost_runs);

}  // namespace aggfit::cli
