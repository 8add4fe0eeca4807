// What every output file records about the run that wrote it (docs/file-formats.md,
// "Provenance"): the aggfit version (version.hpp) and the hash of the command's resolved
// config (Config::hash), set by the command once its config is loaded. HDF5 files get both as
// root attributes when they are closed, summary.json and CSV files as fields or a comment line.
#pragma once

#include <string>

namespace aggfit {

void set_config_hash(const std::string& hash);
// "" while no command has set one (a library user writing files without a config).
std::string config_hash();
// "aggfit 0.1.0 (git 1a2b3c4d5e6f), config 0123456789abcdef": the one-line stamp of text files.
std::string provenance_line();

}  // namespace aggfit
