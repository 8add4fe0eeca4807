// Loads a config file with --set overrides and --threads, as every subcommand does.
#pragma once

#include "app/commands.hpp"
#include "engine/config/config.hpp"

namespace aggfit::cli {

Config load_config(const CommonOptions& options);

}  // namespace aggfit::cli
