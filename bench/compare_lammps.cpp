// aggfit against LAMMPS on the identical Hertz–Mindlin compression (bench/compare-lammps drives
// it). Two modes:
//
//   compare_lammps prepare DIR [steps]  builds the compress_bench packing (coordination 5),
//       zeroes its velocities and writes DIR/packing.data (LAMMPS data file, positions to 17
//       digits), DIR/in.lammps (the same material, contact law, walls, time step, lid motion and
//       step count in LAMMPS's pair granular) and DIR/scene.txt.
//   compare_lammps run DIR              reads DIR/packing.data and DIR/scene.txt, runs the same
//       steps in aggfit on one thread, writes DIR/aggfit-force.txt (step, lid force) and prints
//       "aggfit_loop_seconds T".
//
// The mapping of MODEL.md §2 onto LAMMPS (checked one contact at a time against LAMMPS
// 2022-01-06, docs/performance.md): hertz/material E* = E/(2(1-nu^2)) for pairs; damping tsuji
// with the restitution e_L whose Tsuji alpha equals aggfit's sqrt(5)|beta(e)| (both are
// alpha sqrt(m* k), k = 4/3 E* a against 2 E* a); tangential mindlin with G* from E and nu and
// x_gamma_t = sqrt(4 G*/E*); no rolling resistance on either side. LAMMPS's walls mix their
// moduli differently from its pairs (measured: E_eff = E/(2(1-nu)) and a smaller k_t), so the
// walls get E/(1+nu) and an explicit k_t = 8 G*: the same E* and k_t as aggfit's silica walls.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "bench/compress_scene.hpp"

using namespace aggfit;

namespace {

constexpr double kLidSpeed = 0.05;  // m/s, quasi-static (compress_bench's timed phase)
constexpr int kReportEvery = 500;   // steps between lid-force samples

bench::SceneOptions comparable(double dt) {
  bench::SceneOptions o;
  o.rolling_friction = 0.0;
  o.silica_walls = true;
  o.time_step = dt;
  return o;
}

// Tsuji et al.'s alpha(e) as LAMMPS evaluates it (pair granular, damping tsuji).
double tsuji_alpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

// The LAMMPS restitution whose alpha gives aggfit's damping coefficient: alpha decreases
// monotonically on [0, 1], so bisection.
double lammps_restitution(double e) {
  const double target = std::sqrt(5.0) * std::fabs(damping_ratio_from_restitution(e));
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "compare_lammps: %s\n", message.c_str());
  return 1;
}

int prepare(const std::string& dir, long steps) {
  auto s = bench::make_compress_system(comparable(0.0));
  bench::add_random_packing(*s);
  s->initialize();
  bench::squeeze_to_coordination_5(*s, false);
  const Particles& p = s->particles();
  const double dt = s->time_step(), lid_z = s->walls().back().point.z;
  std::vector<Vec3> x(p.size());
  for (std::size_t a = 0; a < p.size(); ++a) x[p.id[a]] = p.position[a];

  const Material silica{2.0 * 3.1e10 * 1.17, 0.17, 2200.0};
  const double e_star = effective_youngs_modulus(silica, silica);
  const double g_star = effective_shear_modulus(silica, silica);
  const double e_lammps = lammps_restitution(0.85);
  const double x_gamma = std::sqrt(4.0 * g_star / e_star);
  const double nu = silica.poisson_ratio, mu = 0.4;

  std::ofstream data(dir + "/packing.data");
  data.precision(17);
  data << "LAMMPS data file: aggfit compress scene, coordination 5\n\n"
       << p.size() << " atoms\n1 atom types\n\n"
       << -1e-7 << ' ' << bench::kSide + 1e-7 << " xlo xhi\n"
       << -1e-7 << ' ' << bench::kSide + 1e-7 << " ylo yhi\n"
       << -1e-7 << ' ' << bench::kHeight + 1e-7 << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t k = 0; k < x.size(); ++k)
    data << k + 1 << " 1 " << 400e-9 << ' ' << 2200.0 << ' ' << x[k].x << ' ' << x[k].y << ' '
         << x[k].z << '\n';
  std::ofstream scene(dir + "/scene.txt");
  scene.precision(17);
  scene << dt << ' ' << lid_z << ' ' << steps << '\n';

  std::ostringstream law, wall_law;
  law.precision(17);
  wall_law.precision(17);
  law << "hertz/material " << silica.youngs_modulus << ' ' << e_lammps << ' ' << nu
      << " damping tsuji tangential mindlin NULL " << x_gamma << ' ' << mu;
  wall_law << "granular hertz/material " << silica.youngs_modulus / (1.0 + nu) << ' ' << e_lammps
           << ' ' << nu << " damping tsuji tangential mindlin " << 8.0 * g_star << ' ' << x_gamma
           << ' ' << mu;
  std::ofstream in(dir + "/in.lammps");
  in.precision(17);
  in << "# Written by compare_lammps prepare: the scene of bench/compare_lammps.cpp.\n"
     << "units si\natom_style sphere\natom_modify map array\nboundary f f f\n"
     << "comm_modify vel yes\nread_data packing.data\n"
     << "pair_style granular\npair_coeff * * " << law.str() << '\n'
     << "neighbor " << s->options().skin << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "timestep " << dt << '\n'
     << "fix integrate all nve/sphere\n"
     << "variable dz equal " << -kLidSpeed << "*elapsed*dt\n"
     << "region lid plane 0 0 " << lid_z << " 0 0 -1 side in move NULL NULL v_dz units box\n"
     << "fix lid all wall/gran/region " << wall_law.str() << " region lid contacts\n"
     << "fix floor all wall/gran " << wall_law.str() << " zplane 0 NULL\n"
     << "fix side_x all wall/gran " << wall_law.str() << " xplane 0 " << bench::kSide << '\n'
     << "fix side_y all wall/gran " << wall_law.str() << " yplane 0 " << bench::kSide << '\n'
     << "compute lid_force all reduce sum f_lid[4]\n"
     << "thermo_style custom step c_lid_force\nthermo " << kReportEvery << '\n'
     << "thermo_modify format float %.12g\n"
     << "run " << steps << '\n';
  if (!data || !scene || !in) return fail("cannot write into " + dir);
  std::printf("prepared %zu particles, coordination %.2f, dt %.6g s, lid at %.4f um, %ld steps\n",
              p.size(), s->coordination_number(), dt, lid_z * 1e6, steps);
  return 0;
}

int run(const std::string& dir) {
  std::ifstream scene(dir + "/scene.txt");
  double dt = 0, lid_z = 0;
  long steps = 0;
  if (!(scene >> dt >> lid_z >> steps)) return fail(dir + "/scene.txt: not prepared");
  std::ifstream data(dir + "/packing.data");
  std::string line;
  while (std::getline(data, line) && line.rfind("Atoms", 0) != 0) {
  }
  auto s = bench::make_compress_system(comparable(dt));
  long id = 0;
  int type = 0;
  double diameter = 0, density = 0;
  Vec3 x;
  while (data >> id >> type >> diameter >> density >> x.x >> x.y >> x.z)
    s->particles().add(static_cast<ParticleId>(id - 1), x, 0.5 * diameter, density);
  if (s->particles().size() == 0) return fail(dir + "/packing.data: no atoms read");
  PlaneWall& lid = s->walls().back();
  lid.point.z = lid_z;
  lid.velocity = {0, 0, -kLidSpeed};
  s->initialize();
  std::ofstream out(dir + "/aggfit-force.txt");
  out.precision(12);
  out << 0 << ' ' << lid.force.z << '\n';
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; k += kReportEvery) {
    s->run(static_cast<std::uint64_t>(std::min<long>(kReportEvery, steps - k)));
    out << s->step_count() << ' ' << lid.force.z << '\n';
  }
  const double seconds = bench::seconds_since(t0);
  std::printf("aggfit_loop_seconds %.6f\naggfit_particles %zu\naggfit_coordination %.3f\n", seconds,
              s->particles().size(), s->coordination_number());
  return out ? 0 : fail("cannot write " + dir + "/aggfit-force.txt");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (argc < 3 || (mode != "prepare" && mode != "run"))
    return fail("usage: compare_lammps prepare DIR [steps] | compare_lammps run DIR");
  if (mode == "prepare") return prepare(argv[2], argc > 3 ? std::atol(argv[3]) : 20000);
  return run(argv[2]);
}
