// The files of an indentation run: run.h5 (layout in docs/file-formats.md) and run.xdmf, which
// lets ParaView open the snapshots (particles as points, bonds as lines).
#pragma once

#include <string>

#include "engine/config/config.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"

namespace aggfit::cli {

// Writes the run to `path`. `complete` false marks a partial file written while running.
void write_run_h5(const std::string& path, const Config& config, const Aggregate& aggregate,
                  const IndentationResult& r, bool complete);
// XDMF for the snapshots of `r` stored in the HDF5 file named `h5_name` (relative).
std::string run_xdmf(const std::string& h5_name, const IndentationResult& r);

}  // namespace aggfit::cli
