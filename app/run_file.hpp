// The files of an indentation run (layouts in docs/file-formats.md): run.h5; run.xdmf,
// run-bonds.xdmf and run-walls.xdmf, which let ParaView and meshio open the snapshots (particles
// as vertex cells, bonds as lines, the substrate and the punch as squares); run.csv, the record.
#pragma once

#include <string>
#include <vector>

#include "engine/config/config.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"

namespace aggfit::cli {

// Writes the run to `path`. `complete` false marks a partial file written while running.
void write_run_h5(const std::string& path, const Config& config, const Aggregate& aggregate,
                  const IndentationResult& r, bool complete);
struct XdmfFile {
  std::string name, text;
};
// The XDMF files for the snapshots of `r` stored in the HDF5 file named `h5_name` (relative).
std::vector<XdmfFile> run_xdmf(const std::string& h5_name, const IndentationResult& r);
// run.csv: /series with the unit of every column in its header, under a provenance comment.
std::string run_csv(const IndentationResult& r);

}  // namespace aggfit::cli
