#include "app/config_loading.hpp"

#include "calibrate/schema.hpp"
#include "engine/core/provenance.hpp"

namespace aggfit::cli {

Config load_config(const CommonOptions& o) {
  Config c = o.config_text.empty() ? Config::from_file(o.config, aggfit_schema())
                                   : Config::from_yaml(o.config_text, o.config, aggfit_schema());
  for (const auto& s : o.sets) c.apply_override(s);
  if (o.threads > 0) c.apply_override("parallel.threads=" + std::to_string(o.threads));
  set_config_hash(c.hash());  // every file this command writes records it
  return c;
}

}  // namespace aggfit::cli
