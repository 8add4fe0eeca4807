// The input side of docs/testing.md's reliability table: more than a hundred bad inputs across
// configs, the command line, instrument files and HDF5 files, each run against an output
// directory that holds an earlier good result. Every one must exit with its code (2 usage or
// config, 3 data, 5 output), print one error line that names the file, line or key, change
// nothing in the directory and leave nothing behind, and never crash or hang (each run is
// bounded by `timeout`, whose exit 124 fails the case).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "calibrate/core/target.hpp"
#include "tests/support/cli.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return test_temp("aggfit_bad_input_", name); }

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = temp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".aggfit.lock") m[e.path().filename().string()] = read_all(e.path());
  return m;
}

// A curve of `n` points as a three-column TriboScan-style export: depth (nm), load (µN), time.
std::string export_of(const std::vector<double>& h, const std::vector<double>& f,
                      const std::string& depth_unit = "nm") {
  std::string s = "Synthetic\n\nNumber of Points = " + std::to_string(h.size()) + "\nDepth (" +
                  depth_unit + ")\tLoad (uN)\tTime (s)\n";
  for (std::size_t k = 0; k < h.size(); ++k)
    s +=
        std::to_string(h[k]) + "\t" + std::to_string(f[k]) + "\t" + std::to_string(0.02 * k) + "\n";
  return s;
}

// A load-unload triangle: depth 0 → 100 → 0 over `n` points, F = c h^1.5 on loading and a
// stiffer unloading, with the given depth offset and scale.
void triangle(std::size_t n, double scale, double offset, std::vector<double>* h,
              std::vector<double>* f, bool unload = true, int cycles = 1) {
  for (std::size_t k = 0; k < 60; ++k) {  // the approach: out of contact, no force
    h->push_back(offset + scale * (static_cast<double>(k) - 60.0) * 0.5);
    f->push_back(0.0);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(n - 1);
    double u = unload ? 1.0 - std::fabs(2.0 * std::fmod(s * cycles, 1.0) - 1.0) : s;
    const bool down = unload && std::fmod(s * cycles, 1.0) > 0.5;
    h->push_back(offset + scale * 100.0 * u);
    f->push_back(down ? 10.0 * std::max(0.0, (u - 0.6) / 0.4) : 10.0 * std::pow(u, 1.5));
  }
}

// Flips one bit in the first occurrence of `value`'s 8 bytes in the file (raw data of a
// dataset: its checksum no longer matches).
bool flip_bit_of(const fs::path& file, double value) {
  std::string bytes = read_all(file);
  const std::string pattern(reinterpret_cast<const char*>(&value), sizeof value);
  const std::size_t at = bytes.find(pattern);
  if (at == std::string::npos) return false;
  bytes[at + 3] = static_cast<char>(bytes[at + 3] ^ 0x10);
  std::ofstream(file, std::ios::binary) << bytes;
  return true;
}

struct Bad {
  std::string args;  // after the binary; OUT is the output directory
  int code;
  std::string says;  // the error line contains this
};

TEST(BadInput, EveryBadInputIsRefusedInOneLineAndLeavesTheEarlierResultsAlone) {
  const std::string bin = AGGFIT_BINARY;
  const std::string src = AGGFIT_SOURCE_DIR;
  const std::string model =
      write("model.yaml",
            "aggregate: {structure: fcc, particle_count: 60}\n"
            "indentation: {speed: 0.5 m/s, max_displacement: 30 nm, quasi_static: {kinetic_limit: "
            "0, inertial_limit: 0, force_balance: 0}, equilibrate: {kinetic_tolerance: 1e-10}}\n");
  const fs::path out = temp("out");
  // The earlier good results every case runs against.
  ASSERT_EQ(run_aggfit("indent " + model + " -o " + out.string() + " --no-progress").code, 0);
  const auto earlier = files_of(out);

  // Files for the cases.
  const fs::path imported = temp("imported");
  std::string measured;
  for (const auto& e : fs::directory_iterator(src + "/data/measured/synthetic-silica-300"))
    if (e.path().extension() == ".txt") measured += " " + e.path().string();
  ASSERT_EQ(run_aggfit("import" + measured + " -o " + imported.string()).code, 0);
  const MeasuredTarget good = read_target_file((imported / "data.h5").string());
  auto target_with = [&](const std::string& name, auto change) {
    MeasuredTarget t = good;
    change(t);
    const std::string p = temp(name).string();
    write_target_file(p, t);
    return p;
  };
  const std::string nan_mean =
      target_with("nan.h5", [](MeasuredTarget& t) { t.loading[10] = std::nan(""); });
  const std::string huge_mean =
      target_with("huge.h5", [](MeasuredTarget& t) { t.unloading[3] = 1e300; });
  const std::string negative_sd =
      target_with("negsd.h5", [](MeasuredTarget& t) { t.loading_sd[20] = -0.1; });
  const std::string bad_grid =
      target_with("grid.h5", [](MeasuredTarget& t) { std::swap(t.grid[5], t.grid[6]); });
  const std::string zero_ref = target_with("ref.h5", [](MeasuredTarget& t) { t.f_ref = 0; });
  const std::string short_mean =
      target_with("short.h5", [](MeasuredTarget& t) { t.loading.pop_back(); });
  const std::string bad_fmax = target_with("fmax.h5", [](MeasuredTarget& t) { t.f_max[0] = -1; });
  const fs::path flipped = temp("flipped.h5");
  fs::copy_file(imported / "data.h5", flipped);
  ASSERT_TRUE(flip_bit_of(flipped, good.loading[7]));
  const std::string truncated =
      write("truncated.h5", read_all(imported / "data.h5").substr(0, 3000));
  const std::string text_h5 = write("text.h5", "this is not HDF5\n");
  const std::string empty_h5 = write("empty.h5", "");
  const std::string good_data = (imported / "data.h5").string();
  auto calibrate_on = [&](const std::string& data) {
    return "calibrate " + model + " -o OUT --no-progress --set calibration.data=" + data +
           " --set calibration.parameters.0.path=bond.strength_factor";
  };

  const fs::path gen = temp("gen");
  ASSERT_EQ(run_aggfit("generate " + model + " -o " + gen.string() + " --no-progress").code, 0);
  const fs::path agg_flipped = temp("agg_flipped.h5");
  fs::copy_file(gen / "aggregate.h5", agg_flipped);
  {
    // The first particle's radius (200 nm) appears in the radius dataset only.
    ASSERT_TRUE(flip_bit_of(agg_flipped, 2e-7));
  }
  const std::string agg_truncated =
      write("agg_truncated.h5", read_all(gen / "aggregate.h5").substr(0, 2000));
  const std::string coincident =
      write("coincident.txt", "x [nm] y [nm] z [nm] radius [nm]\n0 0 300 200\n0 0 300 200\n");
  const std::string negative_radius = write(
      "negative_radius.txt", "x [nm] y [nm] z [nm] radius [nm]\n0 0 300 -200\n1000 0 300 200\n");
  const std::string table_bad =
      write("table_bad.txt", "x [nm] y [nm] z [nm] radius [nm]\n0 0 300 200\n1 2 three 200\n");
  const std::string run_h5 = (out / "run.h5").string();
  auto indent_with = [&](const std::string& aggregate) {
    return "indent " + model + " -o OUT --no-progress --aggregate " + aggregate;
  };

  // Instrument files.
  std::vector<double> h, f;
  auto curve_file = [&](const std::string& name, std::size_t n, double scale, double offset,
                        bool unload = true, int cycles = 1, const std::string& unit = "nm") {
    h.clear(), f.clear();
    triangle(n, scale, offset, &h, &f, unload, cycles);
    return write(name, export_of(h, f, unit));
  };
  // Depth of the wrong sign: the punch "retreats" while the force rises.
  const std::string negative_depths = curve_file("negative.txt", 400, -1.0, -500.0);
  const std::string loading_only = curve_file("loading_only.txt", 400, 1.0, 0.0, false);
  const std::string cyclic = curve_file("cyclic.txt", 600, 1.0, 0.0, true, 3);
  const std::string kilometres = curve_file("km.txt", 400, 1.0, 0.0, true, 1, "km");
  const std::string constant_depth = curve_file("constant.txt", 400, 0.0, 50.0);
  std::string nan_text = read_all(curve_file("nan_src.txt", 400, 1.0, 0.0));
  nan_text.replace(nan_text.find("\n", 200) + 1, 4, "nan\t");
  const std::string nan_file = write("nan.txt", nan_text);
  const std::string inf_file = write("inf.txt", export_of({0, 1, 1e300, 2, 1, 0, 0, 0, 0, 0, 0, 0},
                                                          {0, 1, 2, 3, 2, 1, 0, 0, 0, 0, 0, 0}));
  const std::string dotdot = write("..txt", read_all(curve_file("dd_src.txt", 400, 1.0, 0.0)));
  const std::string two_col = write("two_col.csv", "h [nm],F [uN]\n1,2\n3\n");
  const std::string header_only = write("header_only.txt", "Depth (nm)\tLoad (uN)\tTime (s)\n");
  const std::string one_line = write("one_line.csv", "h [nm],F [uN]\n1,2\n");
  const std::string garbage = write("garbage.txt", std::string("\x00\xff\x13\x37garbage\x01", 12));
  const std::string empty_txt = write("empty.txt", "");
  const std::string no_header = write("no_header.csv", "1,2\n3,4\n5,6\n");
  const std::string xyz = write("curve.xyz", "1 2\n");
  auto import_of = [&](const std::string& file) { return "import " + file + " -o OUT"; };

  // Config files.
  const std::string unterminated = write("unterminated.yaml", "bond: {radius: \"20 nm}\n");
  const std::string syntax = write("syntax.yaml", "bond: {strength_factor: 1\n");
  const std::string tabs = write("tabs.yaml", "bond:\n\tradius: 20 nm\n");
  const std::string two_docs =
      write("two_docs.yaml", "bond: {strength_factor: 2}\n---\nbond: {}\n");
  const std::string twice = write("twice.yaml", "bond: {strength_factor: 2, strength_factor: 3}\n");
  const std::string section = write("section.yaml", "bonds: {strength_factor: 2}\n");
  const std::string list = write("list.yaml", "bond: [1, 2]\n");
  const std::string scalar = write("scalar.yaml", "42\n");
  const std::string binary = write("binary.yaml", std::string("\x7f"
                                                              "ELF\x02\x01\x01\x00",
                                                              8));
  const std::string big = write("big.yaml", "# " + std::string(1 << 21, 'x') + "\n");
  const std::string fifo = temp("fifo.yaml").string();
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string walls = write("walls.yaml",
                                  "simulate:\n  walls:\n    - {name: a, normal: [0, 0, 1]}\n    - "
                                  "{name: a, point: [0, 0, 1 um], "
                                  "normal: [0, 0, -1]}\n");
  const std::string zero_normal =
      write("zero_normal.yaml", "simulate:\n  walls:\n    - {name: a, normal: [0, 0, 0]}\n");
  const std::string plain_file = write("plain_file", "x");

  const std::string m = " " + model + " -o OUT --no-progress";
  const std::string cm = m + " --set calibration.data=" + good_data +
                         " --set calibration.parameters.0.path=bond.strength_factor"
                         " --set calibration.parameters.0.lower=1"
                         " --set calibration.parameters.0.upper=100";
  const std::string one_wall =
      write("one_wall.yaml", "simulate:\n  walls:\n    - {name: a, normal: [0, 0, 1]}\n");
  const std::vector<Bad> cases = {
      // --set overrides (exit 2, the key named)
      {"indent" + m + " --set bond.strenght_factor=1", 2, "did you mean 'strength_factor'"},
      {"indent" + m + " --set bond.strength_factor=-1", 2, "bond.strength_factor"},
      {"indent" + m + " --set bond.strength_factor=abc", 2, "bond.strength_factor"},
      {"indent" + m + " --set bond.strength_factor=nan", 2, "bond.strength_factor"},
      {"indent" + m + " --set bond.strength_factor=inf", 2, "bond.strength_factor"},
      {"indent" + m + " --set 'bond.radius=20 parsec'", 2, "bond.radius"},
      {"indent" + m + " --set 'bond.radius=20 s'", 2, "bond.radius"},
      {"indent" + m + " --set 'bond.radius=20 nmm'", 2, "bond.radius"},
      {"indent" + m + " --set bond.radius=0", 2, "bond.radius"},
      {"indent" + m + " --set material.poisson_ratio=0.6", 2, "material.poisson_ratio"},
      {"indent" + m + " --set material.shear_modulus=0", 2, "material.shear_modulus"},
      {"indent" + m + " --set material.density=-1", 2, "material.density"},
      {"indent" + m + " --set material.restitution=0", 2, "material.restitution"},
      {"indent" + m + " --set material.restitution=1.5", 2, "material.restitution"},
      {"indent" + m + " --set material.friction=-0.1", 2, "material.friction"},
      {"indent" + m + " --set material.rolling_friction=-1", 2, "material.rolling_friction"},
      {"indent" + m + " --set time.step=-1e-9", 2, "time.step"},
      {"indent" + m + " --set 'time.step=1e-300 s'", 2, "time.step"},
      {"indent" + m + " --set time.rayleigh_fraction=2", 2, "time.rayleigh_fraction"},
      {"indent" + m + " --set time.bond_fraction=0", 2, "time.bond_fraction"},
      {"indent" + m + " --set indentation.speed=-1", 2, "indentation.speed"},
      {"indent" + m + " --set 'indentation.speed=1e-300 m/s'", 2, "indentation.speed"},
      {"indent" + m + " --set 'indentation.max_displacement=1e300 m'", 2,
       "indentation.max_displacement"},
      {"indent" + m + " --set indentation.max_displacement=0", 2, "indentation.max_displacement"},
      {"indent" + m + " --set 'indentation.ramp=1e300 m'", 2, "indentation.ramp"},
      {"indent" + m + " --set 'vdw.cutoff=1 m'", 2, "vdw.cutoff"},
      {"indent" + m + " --set vdw.cutoff=0", 2, "vdw.cutoff"},
      {"indent" + m + " --set 'bond.create_gap=1 m'", 2, "bond.create_gap"},
      {"indent" + m + " --set bond.create_gap=-1", 2, "bond.create_gap"},
      {"indent" + m + " --set neighbor.skin=0", 2, "neighbor.skin"},
      {"indent" + m + " --set 'neighbor.skin=1 m'", 2, "neighbor.skin"},
      {"indent" + m + " --set aggregate.particle_count=0", 2, "aggregate.particle_count"},
      {"indent" + m + " --set aggregate.particle_count=-5", 2, "aggregate.particle_count"},
      {"indent" + m + " --set aggregate.particle_count=1.5", 2, "aggregate.particle_count"},
      {"indent" + m + " --set aggregate.structure=cubic", 2, "aggregate.structure"},
      {"indent" + m + " --set aggregate.seed=-1", 2, "aggregate.seed"},
      {"indent" + m + " --set parallel.threads=0", 2, "parallel.threads"},
      {"indent" + m + " --set damping.local=1", 2, "damping.local"},
      {"indent" + m + " --set damping.global=-1", 2, "damping.global"},
      {"indent" + m + " --set indentation.quasi_static.kinetic_limit=-1", 2,
       "indentation.quasi_static.kinetic_limit"},
      {"indent" + m + " --set vdw.hamaker=abc", 2, "vdw.hamaker"},
      {"indent" + m + " --set =3", 2, "--set"},
      {"indent" + m + " --set bond.strength_factor", 2, "--set"},
      {"indent" + m + " --set bond=3", 2, "bond"},
      {"indent" + m + " --set nosuchsection.key=3", 2, "nosuchsection"},
      {"indent" + m + " --set indentation.snapshots.7.at=0.5", 2, "indentation.snapshots"},
      {"calibrate" + cm + " --set calibration.parameters.0.path=bond.strenght", 2,
       "calibration.parameters.0.path"},
      {"calibrate" + m + " --set calibration.data=/nonexistent", 2, "calibration.data"},
      {"calibrate" + cm + " --set calibration.driver=nosuch", 2, "calibration.driver"},
      {"calibrate" + cm + " --set calibration.max_evaluations=0", 2, "calibration.max_evaluations"},
      {"sweep" + m + " --set sweep.design=nosuch", 2, "sweep.design"},
      {"sweep" + m + " --set sweep.samples=0", 2, "sweep.samples"},
      // config files (exit 2, the file named)
      {"indent " + unterminated + " -o OUT", 2, unterminated},
      {"indent " + syntax + " -o OUT", 2, syntax},
      {"indent " + tabs + " -o OUT", 2, tabs},
      {"indent " + two_docs + " -o OUT", 2, "second YAML document"},
      {"indent " + twice + " -o OUT", 2, "given twice"},
      {"indent " + section + " -o OUT", 2, "bonds"},
      {"indent " + list + " -o OUT", 2, list},
      {"indent " + scalar + " -o OUT", 2, scalar},
      {"indent " + binary + " -o OUT", 2, binary},
      {"indent " + big + " -o OUT", 2, "larger than 1 MiB"},
      {"indent /dev/zero -o OUT", 2, "not a regular file"},
      {"indent " + fifo + " -o OUT", 2, "not a regular file"},
      {"indent " + temp("").string() + " -o OUT", 2, "CONFIG"},
      {"indent /nonexistent.yaml -o OUT", 2, "nonexistent.yaml"},
      {"simulate " + walls + " -o OUT", 2, "simulate.walls.1.name"},
      {"simulate " + zero_normal + " -o OUT", 2, "simulate.walls.0.normal"},
      {"simulate " + one_wall + " -o OUT --set 'simulate.duration=1e300 s'", 2,
       "simulate.duration"},
      {"simulate " + one_wall +
           " -o OUT --set simulate.source=lattice --set "
           "'simulate.lattice.ball_radius=1 m'",
       2, "simulate.lattice.ball_radius"},
      // 9e7 sites of 400 nm spheres: 1.5 TB (decision 63), more than any machine of ours.
      {"simulate " + one_wall +
           " -o OUT --set simulate.source=lattice --set "
           "'simulate.lattice.ball_radius=100 um'",
       2, "simulate.lattice.ball_radius: 9.18e+07 particles need about"},
      {"indent" + m + " --set aggregate.particle_count=10000000", 2,
       "aggregate.particle_count: 1e+07 particles need about 160 GB"},
      {"simulate " + one_wall + " -o OUT --set 'simulate.packing.box_max=[1 m, 1 m, 1 m]'", 2,
       "simulate.packing.box_max"},
      {"indent" + m + " --set aggregate.vacancy_fraction=0.9999999999", 2,
       "aggregate.vacancy_fraction"},
      {"synthesize" + m + " --set 'synthetic.rate=1e-300 m/s'", 2, "synthetic.rate"},
      // the command line (exit 2, in aggfit's words)
      {"indnet" + m, 2, "did you mean 'indent'"},
      {"calibrat" + m, 2, "did you mean 'calibrate'"},
      {"indent" + m + " --thread 2", 2, "did you mean '--threads'"},
      {"indent" + m + " --sett a=b", 2, "did you mean '--set'"},
      {"indent " + model, 2, "--output"},
      {"indent -o OUT", 2, "CONFIG"},
      {"indent" + m + " --threads 0", 2, "--threads"},
      {"indent" + m + " --threads abc", 2, "--threads"},
      {"calibrate" + m + " --worker-timeout -1", 2, "--worker-timeout"},
      {"", 2, "a command is required"},
      {"indent" + m + " extra_argument", 2, "extra_argument"},
      {"import -o OUT", 2, "FILE"},
      {"import " + negative_depths + " -o OUT --format nosuch", 2, "--format"},
      {"indent " + model + " -o " + plain_file, 5, plain_file},
      // instrument files (exit 3, the file named)
      {import_of(negative_depths), 3, negative_depths},
      {import_of(loading_only), 3, "no unloading branch"},
      {import_of(cyclic), 3, "more than one loading cycle"},
      {import_of(kilometres), 3, "check the depth unit"},
      {import_of(constant_depth), 3, constant_depth},
      {import_of(nan_file), 3, nan_file},
      {import_of(inf_file), 3, inf_file},
      {import_of(dotdot), 3, dotdot},
      {import_of(two_col), 3, two_col},
      {import_of(header_only), 3, header_only},
      {import_of(one_line), 3, one_line},
      {import_of(garbage), 3, garbage},
      {import_of(empty_txt), 3, empty_txt},
      {import_of(no_header), 3, no_header},
      {import_of(xyz), 3, xyz},
      {import_of("/nonexistent.txt"), 3, "nonexistent.txt"},
      {import_of(temp("").string()), 3, temp("").string()},
      {import_of(src + "/tests/data/indentation/triboscan_results_export.txt"), 3,
       "triboscan_results_export.txt"},
      // HDF5 files (exit 3, the file named)
      {calibrate_on(nan_mean), 3, "/mean/loading"},
      {calibrate_on(huge_mean), 3, "/mean/unloading"},
      {calibrate_on(negative_sd), 3, "/mean/loading_sd"},
      {calibrate_on(bad_grid), 3, "/grid"},
      {calibrate_on(zero_ref), 3, "F_ref"},
      {calibrate_on(short_mean), 3, "/mean/loading"},
      {calibrate_on(bad_fmax), 3, "F_max"},
      {calibrate_on(flipped.string()), 3, flipped.string()},
      {calibrate_on(truncated), 3, truncated},
      {calibrate_on(text_h5), 3, text_h5},
      {calibrate_on(empty_h5), 3, empty_h5},
      {calibrate_on(run_h5), 3, "not a data.h5"},
      {indent_with(run_h5), 3, "the output of aggfit indent"},
      {indent_with(agg_flipped.string()), 3, agg_flipped.string()},
      {indent_with(agg_truncated), 3, agg_truncated},
      {indent_with(text_h5), 3, text_h5},
      {indent_with(coincident), 3, "at the same position"},
      {indent_with(negative_radius), 3, "radius must be > 0"},
      {indent_with(table_bad), 3, table_bad},
      {"report " + temp("").string(), 3, "no journal.h5"},
  };
  ASSERT_GE(cases.size(), 100u);
  int crashes = 0, hangs = 0;
  for (const Bad& c : cases) {
    std::string args = c.args;
    for (std::size_t at; (at = args.find("OUT")) != std::string::npos;)
      args.replace(at, 3, out.string());
    SCOPED_TRACE(args.substr(0, 240));
    const CliRun r = run_command("timeout 60 " + bin + " " + args, "aggfit_bad_input_");
    hangs += r.code == 124;
    crashes += r.code < 0 || r.code > 128;
    EXPECT_EQ(r.code, c.code) << r.err;
    // One error line, the last (a study may announce itself on the line before).
    const std::size_t at = r.err.find("aggfit");
    const std::size_t line = r.err.rfind("aggfit", r.err.size() > 1 ? r.err.size() - 2 : 0);
    EXPECT_NE(at, std::string::npos) << r.err;
    EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n' &&
                r.err.find('\n', line) == r.err.size() - 1)
        << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << "expected '" << c.says << "' in " << r.err;
    const auto now = files_of(out);
    std::string names;
    for (const auto& [n, bytes] : now)
      names += " " + n + (earlier.count(n) && earlier.at(n) == bytes ? "" : "*");
    EXPECT_TRUE(now == earlier)
        << "the earlier results are intact, nothing left behind (* changed):" << names;
  }
  EXPECT_EQ(crashes, 0);
  EXPECT_EQ(hangs, 0);
  fs::remove(fifo);
}

}  // namespace
}  // namespace aggfit::testing
