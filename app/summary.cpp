#include "app/summary.hpp"

#include <iostream>

#include "calibrate/mpi/cluster.hpp"

namespace aggfit::cli {

bool commit_with_summary(OutputDir& out, const nlohmann::ordered_json& summary,
                         const std::string& name, bool json) {
  const std::string text = summary.dump(2) + "\n";
  out.write_text(name, text);
  out.commit();
  if (json) std::cout << text;
  return !json;
}

std::string mpi_ranks_text(const std::string& backend) {
  if (backend != "mpi") return "";
  return " of " + std::to_string(mpi::size() - 1) + " MPI worker ranks";
}

}  // namespace aggfit::cli
