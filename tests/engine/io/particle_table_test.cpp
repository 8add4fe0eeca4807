#include "engine/io/particle_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/core/errors.hpp"

namespace aggfit::testing {
namespace {

std::string write_temp(const std::string& name, const std::string& content) {
  const auto dir = std::filesystem::temp_directory_path() / "aggfit_table_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string error_of(const std::string& content) {
  const std::string path = write_temp("bad.txt", content);
  try {
    read_particle_table(path);
  } catch (const DataFormatError& e) {
    return std::string(e.what()).substr(path.size());
  }
  return "<no error>";
}

TEST(ParticleTable, ReadsUnitsCommentsAndSeparators) {
  const std::string path = write_temp(
      "ok.txt",
      "# two spheres\n x [nm], y [nm], z [um], d [nm]\n0, 0, 0.2, 400\r\n\n500;0;0.25;300 # c\n");
  const auto s = read_particle_table(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].position.z, 0.2e-6);
  EXPECT_DOUBLE_EQ(s[0].radius, 200e-9) << "diameter column halved";
  EXPECT_DOUBLE_EQ(s[1].position.x, 500e-9);
  EXPECT_DOUBLE_EQ(s[1].radius, 150e-9);
}

TEST(ParticleTable, ErrorsNameTheLine) {
  EXPECT_EQ(error_of("x [m] y [m] z [m] radius [m]\n1 2 3 0.1\n1 2 x 0.1\n"),
            ":3: 'x' is not a number");
  EXPECT_EQ(error_of("x [m] y [m] z [m] radius [m]\n1 2 3\n"), ":2: expected 4 values, found 3");
  EXPECT_EQ(error_of("x [m] y [m] z [m] radius [m]\n1 2 3 -1\n"), ":2: radius must be > 0");
  EXPECT_EQ(error_of("x [m] y [m] z [m] radius [kg]\n"),
            ":1: column 'radius': unit 'kg' is not a length");
  EXPECT_EQ(error_of("x y z r\n"), ":1: column 'x' has no [unit]");
  EXPECT_EQ(error_of("a [m] y [m] z [m] r [m]\n"), ":1: column 1 must be 'x', found 'a'");
  EXPECT_EQ(error_of("x [m] y [m] z [m] r [m]\n"), ": no particles");
}

TEST(ParticleTable, MissingFile) {
  EXPECT_THROW(read_particle_table("/nonexistent/table.txt"), DataFormatError);
}

}  // namespace
}  // namespace aggfit::testing
