#include "engine/io/hdf5_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace aggfit::testing {
namespace {

TEST(Hdf5File, WritesAndReadsBackDatasetsExactly) {
  const std::string path = (std::filesystem::temp_directory_path() / "aggfit_h5_test.h5").string();
  {
    Hdf5File f(path, Hdf5File::Mode::kCreate);
    f.create_group("/series");
    f.write("/series/time", std::vector<double>{0.0, 1e-9, 2e-9}, 1, "s");
    f.write("/series/table", std::vector<double>{1, 2, 3, 4, 5, 6}, 3, "N, m, 1");
    f.write("/particles/id", std::vector<std::int64_t>{5, 3, 9});
    f.write("/particles/position", std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}, "m");
    f.write_attribute("/", "time_step", 3.7e-11, "s");
    f.write_attribute("/", "source", std::string("rayleigh"));
    f.close();
  }
  Hdf5File f(path, Hdf5File::Mode::kRead);
  EXPECT_EQ(f.read_doubles("/series/time"), (std::vector<double>{0.0, 1e-9, 2e-9}));
  std::size_t cols = 0;
  EXPECT_EQ(f.read_doubles("/series/table", &cols), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(cols, 3u);
  EXPECT_EQ(f.read_integers("/particles/id"), (std::vector<std::int64_t>{5, 3, 9}));
  EXPECT_EQ(f.read_doubles("/particles/position", &cols), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(f.exists("/series"));
  EXPECT_FALSE(f.exists("/nothing"));
  EXPECT_THROW(f.read_doubles("/nothing"), std::runtime_error);
}

TEST(Hdf5File, UnopenableFileNamesThePath) {
  try {
    Hdf5File f("/nonexistent/dir/x.h5", Hdf5File::Mode::kRead);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.h5"), std::string::npos);
  }
}

}  // namespace
}  // namespace aggfit::testing
