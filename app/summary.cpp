#include "app/summary.hpp"

#include <iostream>

namespace aggfit::cli {

bool commit_with_summary(OutputDir& out, const nlohmann::ordered_json& summary,
                         const std::string& name, bool json) {
  const std::string text = summary.dump(2) + "\n";
  out.write_text(name, text);
  out.commit();
  if (json) std::cout << text;
  return !json;
}

}  // namespace aggfit::cli
