#include "app/run_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/provenance.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit::cli {

void write_run_h5(const std::string& path, const Config& config, const Aggregate& aggregate,
                  const IndentationResult& r, bool complete) {
  Hdf5File f(path, Hdf5File::Mode::kCreate);
  f.write_attribute("/", "aggfit_command", "indent");
  f.write_attribute("/", "complete", complete ? 1.0 : 0.0, "1");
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
    f.write_attribute(g, "h", sn.h, "m");
    f.write_attribute(g, "time", sn.time, "s");
    f.write(g + "/id", sn.id);
    std::vector<std::int64_t> vertices(sn.id.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) vertices[v] = static_cast<std::int64_t>(v);
    f.write_matrix(g + "/vertices", vertices, 1);  // the XDMF's vertex cells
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
  f.write_attribute("/analysis", "E_tot", r.energies.total, "J");
  f.write_attribute("/analysis", "E_el", r.energies.elastic, "J");
  f.write_attribute("/analysis", "E_pl", r.energies.plastic, "J");
  f.write_attribute("/analysis", "F_max", r.max_force, "N");
  // No breakage: NaN, the one sentinel of every file (docs/file-formats.md; JSON writes null).
  f.write_attribute("/analysis", "breakage_force",
                    r.breakage.found ? r.breakage.force : std::nan(""), "N");
  f.write_attribute("/analysis", "energy_balance_error", r.energy_balance_error, "1");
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
    f.write_attribute("/analysis/broken_bond_map", "section_height", diameter, "m");
    if (!where.empty()) {
      f.write("/analysis/broken_bond_map/position", where, "m");
      f.write("/analysis/broken_bond_map/mode", how);
      f.write("/analysis/broken_bond_map/section", section);
    }
  }
  // The pieces the intact bonds hold together at the end, largest first (docs/decisions.md 68).
  {
    const Fragments& fr = r.fragments;
    std::vector<std::int64_t> particles;
    std::vector<double> share;
    std::vector<Vec3> shift;
    for (const Fragment& piece : fr.pieces) {
      particles.push_back(static_cast<std::int64_t>(piece.particles));
      share.push_back(piece.mass_share);
      shift.push_back(piece.shift);
    }
    f.create_group("/analysis/fragments");
    f.write_attribute("/analysis/fragments", "initial_count", static_cast<double>(fr.initial_count),
                      "1");
    if (!particles.empty()) {
      f.write("/analysis/fragments/particles", particles);
      f.write("/analysis/fragments/mass_share", share, 1, "1");
      f.write("/analysis/fragments/shift", shift, "m");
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
      f.write_attribute(g, "depth", profiles[k].depth, "m");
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

namespace {

// An XDMF 3 DataItem: a dataset of the HDF5 file `h5`, or numbers inline (format "XML").
std::string hdf_item(const std::string& h5, const std::string& path, std::size_t rows, int cols,
                     const char* type) {
  std::ostringstream d;
  d << "<DataItem Dimensions=\"" << rows;
  if (cols > 1) d << " " << cols;
  d << "\" NumberType=\"" << type << "\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << path
    << "</DataItem>";
  return d.str();
}

std::string xml_item(const std::vector<double>& values, std::size_t rows, int cols,
                     const char* type) {
  std::ostringstream d;
  d.precision(17);
  d << "<DataItem Dimensions=\"" << rows << " " << cols << "\" NumberType=\"" << type
    << "\" Precision=\"8\" Format=\"XML\">";
  for (std::size_t k = 0; k < values.size(); ++k) d << (k ? " " : "") << values[k];
  d << "</DataItem>";
  return d.str();
}

std::string header(const char* what) {
  return std::string("<?xml version=\"1.0\" ?>\n<!-- ") + provenance_line() + ": " + what +
         " (docs/file-formats.md) -->\n<Xdmf Version=\"3.0\">\n<Domain>\n";
}

const char* const kFooter = "</Grid>\n</Domain>\n</Xdmf>\n";

}  // namespace

std::vector<XdmfFile> run_xdmf(const std::string& h5, const IndentationResult& r) {
  // Particles: vertex cells (connectivity /snapshots/K/vertices), so that glyph and threshold
  // filters see cells; the stress as a tensor; the position again as a vector field, which
  // meshio's time-series reader (a fixed mesh, fields per step) needs to see particles move.
  std::ostringstream p;
  p << header("particles at the snapshots")
    << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& sn = r.snapshots[k];
    const std::string g = "/snapshots/" + std::to_string(k);
    const std::size_t n = sn.id.size();
    p << "<Grid Name=\"" << sn.label << "\" GridType=\"Uniform\">\n"
      << "<Time Value=\"" << sn.time << "\"/>\n"
      << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\">" << hdf_item(h5, g + "/vertices", n, 1, "Int")
      << "</Topology>\n"
      << "<Geometry GeometryType=\"XYZ\">" << hdf_item(h5, g + "/position", n, 3, "Float")
      << "</Geometry>\n";
    p << "<Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">"
      << hdf_item(h5, g + "/id", n, 1, "Int") << "</Attribute>\n";
    for (const char* a : {"radius", "force_sum", "stress_radial", "stress_hoop", "stress_axial"})
      p << "<Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">"
        << hdf_item(h5, g + "/" + a, n, 1, "Float") << "</Attribute>\n";
    for (const char* a : {"position", "velocity"})
      p << "<Attribute Name=\"" << a << "\" AttributeType=\"Vector\" Center=\"Node\">"
        << hdf_item(h5, g + "/" + a, n, 3, "Float") << "</Attribute>\n";
    p << "<Attribute Name=\"stress\" AttributeType=\"Tensor\" Center=\"Node\">"
      << hdf_item(h5, g + "/stress", n, 9, "Float") << "</Attribute>\n</Grid>\n";
  }
  p << kFooter;

  // Bonds: every bond of the start (intact or broken) in every snapshot, so the cells are the
  // same at every time; `intact` and `normal_force` per cell.
  std::ostringstream b;
  b << header("bonds at the snapshots")
    << "<Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& sn = r.snapshots[k];
    const std::string g = "/snapshots/" + std::to_string(k);
    const std::size_t m = sn.bond_a.size();
    if (m == 0) continue;
    b << "<Grid Name=\"" << sn.label << " bonds\" GridType=\"Uniform\">\n"
      << "<Time Value=\"" << sn.time << "\"/>\n"
      << "<Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"" << m
      << "\">" << hdf_item(h5, g + "/bonds", m, 2, "Int") << "</Topology>\n"
      << "<Geometry GeometryType=\"XYZ\">"
      << hdf_item(h5, g + "/position", sn.id.size(), 3, "Float") << "</Geometry>\n"
      << "<Attribute Name=\"intact\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << hdf_item(h5, g + "/bond_intact", m, 1, "Int") << "</Attribute>\n"
      << "<Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << hdf_item(h5, g + "/bond_normal_force", m, 1, "Float") << "</Attribute>\n</Grid>\n";
  }
  b << kFooter;

  // The substrate (z = 0) and the punch face (z = top - h) as squares three aggregate radii
  // wide about the load axis; the planes are unbounded in the model, the squares only show
  // where they are. Small, so inline. Cell field `wall`: 0 substrate, 1 punch.
  std::ostringstream w;
  w << header("the substrate and the punch at the snapshots")
    << "<Grid Name=\"walls\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Snapshot& sn : r.snapshots) {
    const double half = 1.5 * r.aggregate_radius, x = sn.axis.x, y = sn.axis.y;
    std::vector<double> corners;
    for (const double z : {0.0, r.top_z - sn.h})
      for (const auto& [dx, dy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
        corners.insert(corners.end(), {x + dx * half, y + dy * half, z});
    w << "<Grid Name=\"" << sn.label << " walls\" GridType=\"Uniform\">\n"
      << "<Time Value=\"" << sn.time << "\"/>\n"
      << "<Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"2\">"
      << xml_item({0, 1, 2, 3, 4, 5, 6, 7}, 2, 4, "Int") << "</Topology>\n"
      << "<Geometry GeometryType=\"XYZ\">" << xml_item(corners, 8, 3, "Float") << "</Geometry>\n"
      << "<Attribute Name=\"wall\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << xml_item({0, 1}, 2, 1, "Int") << "</Attribute>\n</Grid>\n";
  }
  w << kFooter;
  return {{"run.xdmf", p.str()}, {"run-bonds.xdmf", b.str()}, {"run-walls.xdmf", w.str()}};
}

std::string run_csv(const IndentationResult& r) {
  std::ostringstream c;
  c.precision(17);
  c << "# " << provenance_line() << ": the indentation record (run.h5 /series)\n"
    << "time [s],h [m],punch_force [N],substrate_force [N],intact_bonds [1],broken_bonds [1],"
       "kinetic_energy [J],work [J],drift [m],punch_speed [m/s],inertial_number [1],"
       "unloading [1],hold [1]\n";
  for (const IndentationSample& x : r.series)
    c << x.time << ',' << x.h << ',' << x.punch_force << ',' << x.substrate_force << ','
      << x.intact_bonds << ',' << x.broken_bonds << ',' << x.kinetic_energy << ',' << x.work << ','
      << x.drift << ',' << x.punch_speed << ',' << x.inertial_number << ',' << (x.unloading ? 1 : 0)
      << ',' << static_cast<int>(x.hold) << '\n';
  return c.str();
}

}  // namespace aggfit::cli
