#include "app/run_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/io/hdf5_file.hpp"

namespace aggfit::cli {

void write_run_h5(const std::string& path, const Config& config, const Aggregate& aggregate,
                  const IndentationResult& r, bool complete) {
  Hdf5File f(path, Hdf5File::Mode::kCreate);
  f.write_attribute("/", "aggfit_command", "indent");
  f.write_attribute("/", "complete", complete ? 1.0 : 0.0);
  f.write_attribute("/", "config", config.to_yaml());
  write_aggregate(f, "/aggregate", aggregate);

  f.create_group("/series");
  const auto& s = r.series;
  auto column = [&](const char* name, const char* unit, auto get) {
    std::vector<double> v;
    for (const IndentationSample& x : s) v.push_back(get(x));
    f.write(std::string("/series/") + name, v, 1, unit);
  };
  column("time", "s", [](const IndentationSample& x) { return x.time; });
  column("h", "m", [](const IndentationSample& x) { return x.h; });
  column("punch_force", "N", [](const IndentationSample& x) { return x.punch_force; });
  column("substrate_force", "N", [](const IndentationSample& x) { return x.substrate_force; });
  column("intact_bonds", "", [](const IndentationSample& x) { return double(x.intact_bonds); });
  column("broken_bonds", "", [](const IndentationSample& x) { return double(x.broken_bonds); });
  column("kinetic_energy", "J", [](const IndentationSample& x) { return x.kinetic_energy; });
  column("work", "J", [](const IndentationSample& x) { return x.work; });
  column("drift", "m", [](const IndentationSample& x) { return x.drift; });
  column("punch_speed", "m/s", [](const IndentationSample& x) { return x.punch_speed; });
  column("inertial_number", "", [](const IndentationSample& x) { return x.inertial_number; });
  column("unloading", "", [](const IndentationSample& x) { return x.unloading ? 1.0 : 0.0; });
  // 0 moving, 1 a hold began (out of equilibrium), 2 a hold ended (relaxed): MODEL.md §6a.
  column("hold", "", [](const IndentationSample& x) { return static_cast<double>(x.hold); });

  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& sn = r.snapshots[k];
    const std::string g = "/snapshots/" + std::to_string(k);
    f.create_group(g);
    f.write_attribute(g, "label", sn.label);
    f.write_attribute(g, "h", sn.h);
    f.write_attribute(g, "time", sn.time);
    f.write(g + "/id", sn.id);
    f.write(g + "/position", sn.position, "m");
    f.write(g + "/velocity", sn.velocity, "m/s");
    f.write(g + "/radius", sn.radius, 1, "m");
    f.write(g + "/force_sum", sn.force_sum, 1, "N");
    f.write(g + "/stress", sn.stress, 9, "Pa");
    f.write(g + "/stress_radial", sn.stress_radial, 1, "Pa");
    f.write(g + "/stress_hoop", sn.stress_hoop, 1, "Pa");
    f.write(g + "/stress_axial", sn.stress_axial, 1, "Pa");
    std::vector<std::int64_t> ends;
    for (std::size_t b = 0; b < sn.bond_a.size(); ++b) {
      ends.push_back(sn.bond_a[b]);
      ends.push_back(sn.bond_b[b]);
    }
    if (!ends.empty()) {
      f.write(g + "/bonds", ends, 2);
      f.write(g + "/bond_intact", sn.bond_intact);
      f.write(g + "/bond_normal_force", sn.bond_normal_force, 1, "N");
    }
  }
  if (!complete) {
    f.close();
    return;
  }

  f.create_group("/analysis");
  f.write("/analysis/loading_h", r.loading.h, 1, "m");
  f.write("/analysis/loading_force", r.loading.f, 1, "N");
  f.write("/analysis/unloading_h", r.unloading.h, 1, "m");
  f.write("/analysis/unloading_force", r.unloading.f, 1, "N");
  f.write_attribute("/analysis", "E_tot", r.energies.total);
  f.write_attribute("/analysis", "E_el", r.energies.elastic);
  f.write_attribute("/analysis", "E_pl", r.energies.plastic);
  f.write_attribute("/analysis", "F_max", r.max_force);
  // No breakage: NaN, the one sentinel of every file (docs/file-formats.md; JSON writes null).
  f.write_attribute("/analysis", "breakage_force",
                    r.breakage.found ? r.breakage.force : std::nan(""));
  f.write_attribute("/analysis", "energy_balance_error", r.energy_balance_error);
  const BondTable& bt = r.bonds;
  f.create_group("/bonds");
  f.write("/bonds/id_i", std::vector<std::int64_t>(bt.id_i.begin(), bt.id_i.end()));
  f.write("/bonds/id_j", std::vector<std::int64_t>(bt.id_j.begin(), bt.id_j.end()));
  std::vector<std::int64_t> mode, step;
  for (std::size_t b = 0; b < bt.size(); ++b) {
    mode.push_back(static_cast<std::int64_t>(bt.mode[b]));
    step.push_back(bt.intact[b] ? -1 : static_cast<std::int64_t>(bt.broken_step[b]));
  }
  f.write("/bonds/mode", mode);
  f.write_attribute("/bonds/mode", "values", "0 intact, 1 tension, 2 shear");
  f.write("/bonds/broken_step", step);
  f.write("/bonds/broken_at", bt.broken_at, "m");
  // The map of broken bonds in x-y sections: where each broke, and its section (horizontal
  // slices one particle diameter thick, counted from the substrate).
  {
    const double diameter = r.structure.particle_diameter;
    std::vector<Vec3> where;
    std::vector<std::int64_t> how, section;
    for (std::size_t b = 0; b < bt.size(); ++b) {
      if (bt.intact[b]) continue;
      where.push_back(bt.broken_at[b]);
      how.push_back(static_cast<std::int64_t>(bt.mode[b]));
      section.push_back(static_cast<std::int64_t>(std::floor(bt.broken_at[b].z / diameter)));
    }
    f.create_group("/analysis/broken_bond_map");
    f.write_attribute("/analysis/broken_bond_map", "section_height", diameter);
    if (!where.empty()) {
      f.write("/analysis/broken_bond_map/position", where, "m");
      f.write("/analysis/broken_bond_map/mode", how);
      f.write("/analysis/broken_bond_map/section", section);
    }
  }
  // Fig. 8 and Fig. 9 analyses at maximum displacement.
  for (const Snapshot& sn : r.snapshots) {
    if (sn.label != "max") continue;
    const double spacing = config.number("indentation.layer_spacing");
    const auto layers = static_cast<int>(config.integer("indentation.layers"));
    const auto profiles =
        layer_forces(sn, r.top_z - sn.h, r.aggregate_radius, spacing, layers, r.max_force);
    for (std::size_t k = 0; k < profiles.size(); ++k) {
      const std::string g = "/analysis/layers/" + std::to_string(k);
      f.create_group(g);
      f.write_attribute(g, "depth", profiles[k].depth);
      f.write(g + "/radius", profiles[k].radius, 1, "m");
      f.write(g + "/force", profiles[k].force, 1, "F / F_max");
    }
    const RadialProfile radial = radial_forces(sn, r.structure.particle_diameter);
    f.create_group("/analysis/radial_forces");
    f.write("/analysis/radial_forces/radius", radial.radius, 1, "m");
    f.write("/analysis/radial_forces/mean_force", radial.mean_force, 1, "N");
    f.write("/analysis/radial_forces/count", radial.count);
  }
  f.close();
}

std::string run_xdmf(const std::string& h5, const IndentationResult& r) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto data = [&](const std::string& path, std::size_t rows, int cols, const char* type) {
    std::ostringstream d;
    d << "<DataItem Dimensions=\"" << rows;
    if (cols > 1) d << " " << cols;
    d << "\" NumberType=\"" << type << "\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << path
      << "</DataItem>";
    return d.str();
  };
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& sn = r.snapshots[k];
    const std::string g = "/snapshots/" + std::to_string(k);
    const std::size_t n = sn.id.size();
    x << "<Grid Name=\"" << sn.label << "\" GridType=\"Uniform\">\n"
      << "<Time Value=\"" << sn.time << "\"/>\n"
      << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "<Geometry GeometryType=\"XYZ\">" << data(g + "/position", n, 3, "Float")
      << "</Geometry>\n";
    for (const char* a : {"radius", "force_sum", "stress_radial", "stress_hoop", "stress_axial"})
      x << "<Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">"
        << data(g + "/" + a, n, 1, "Float") << "</Attribute>\n";
    x << "<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
      << data(g + "/velocity", n, 3, "Float") << "</Attribute>\n</Grid>\n";
  }
  x << "</Grid>\n";
  x << "<Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& sn = r.snapshots[k];
    if (sn.bond_a.empty()) continue;
    const std::string g = "/snapshots/" + std::to_string(k);
    const std::size_t m = sn.bond_a.size();
    x << "<Grid Name=\"" << sn.label << " bonds\" GridType=\"Uniform\">\n"
      << "<Time Value=\"" << sn.time << "\"/>\n"
      << "<Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"" << m
      << "\">" << data(g + "/bonds", m, 2, "Int") << "</Topology>\n"
      << "<Geometry GeometryType=\"XYZ\">" << data(g + "/position", sn.id.size(), 3, "Float")
      << "</Geometry>\n"
      << "<Attribute Name=\"intact\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << data(g + "/bond_intact", m, 1, "Int") << "</Attribute>\n"
      << "<Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << data(g + "/bond_normal_force", m, 1, "Float") << "</Attribute>\n</Grid>\n";
  }
  x << "</Grid>\n</Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace aggfit::cli
