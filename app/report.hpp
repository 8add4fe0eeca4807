// report.html of a calibration: self-contained (plots as inline SVG drawn by gnuplot), opens
// offline. Built from DIR/journal.h5, DIR/target.h5 and, when the calibration finished,
// DIR/summary.json, so `aggfit report DIR` regenerates it at any time, also after a kill.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace aggfit::cli {

// The HTML, from DIR's journal and target and `summary` (DIR/summary.json when null and
// present). Throws DataFormatError if DIR has no journal.
std::string build_report(const std::string& dir, const nlohmann::ordered_json* summary = nullptr);

// `json`: the summary ({"command": "report", ...}) on stdout instead of the text line.
// The report of a finished sweep's directory, rebuilt from its summary.json (`summary`, as
// parsed), sweep.h5 and config.resolved.yaml (app/sweep_command.cpp). Throws DataFormatError
// naming the file.
std::string build_sweep_report(const std::string& dir, const nlohmann::ordered_json& summary);

// A calibration's directory (journal.h5, target.h5) or a sweep's (summary.json of a sweep).
int run_report(const std::string& dir, bool json = false);

}  // namespace aggfit::cli
