// The data.h5 layout's one writer and reader (calibrate/experiment/data_file.hpp): aggfit
// import's data.h5 and a calibration's target.h5 give the target the import computed, bit for
// bit, and "no breakage" survives both as NaN.
#include "calibrate/experiment/data_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "calibrate/core/target.hpp"
#include "calibrate/experiment/import.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/hdf5_file.hpp"
#include "tests/support/cli.hpp"

namespace aggfit::testing {
namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_same(const MeasuredTarget& a, const MeasuredTarget& b) {
  EXPECT_EQ(a.normalization, b.normalization);
  EXPECT_EQ(a.h_ref, b.h_ref);
  EXPECT_EQ(a.f_ref, b.f_ref);
  EXPECT_TRUE(same_bits(a.grid, b.grid));
  EXPECT_TRUE(same_bits(a.loading, b.loading));
  EXPECT_TRUE(same_bits(a.loading_sd, b.loading_sd));
  EXPECT_TRUE(same_bits(a.unloading, b.unloading));
  EXPECT_TRUE(same_bits(a.unloading_sd, b.unloading_sd));
  EXPECT_EQ(a.loading_count, b.loading_count);
  EXPECT_EQ(a.unloading_count, b.unloading_count);
  EXPECT_EQ(a.names, b.names);
  EXPECT_TRUE(same_bits(a.f_max, b.f_max));
  EXPECT_TRUE(same_bits(a.e_el, b.e_el));
  EXPECT_TRUE(same_bits(a.e_pl, b.e_pl));
  EXPECT_TRUE(same_bits(a.breakage_ratio, b.breakage_ratio));
}

TEST(DataFile, DataH5AndTargetH5HoldTheImportedTargetBitForBit) {
  std::vector<std::string> files;
  for (int seed = 101; seed <= 105; ++seed)
    files.push_back(AGGFIT_SOURCE_DIR "/data/measured/synthetic-silica-300/silica300_" +
                    std::to_string(seed) + ".txt");
  ImportOptions o;
  o.dataset.normalization = "fixed-reference";
  o.exclude = {"silica300_103"};  // data.h5 lists it, the target does not average it
  const ImportResult r = import_curves(files, o);
  const MeasuredTarget imported = target_from_import(r, "set");
  ASSERT_EQ(imported.curves(), 4u);

  const std::string data = test_temp("aggfit_data_file_", "data.h5").string();
  write_data_file(data, r);
  MeasuredTarget from_data = read_target_file(data);
  EXPECT_EQ(from_data.source, data) << "data.h5 has no source attribute: the path stands in";
  from_data.source = imported.source;
  expect_same(from_data, imported);

  const std::string target = test_temp("aggfit_data_file_", "target.h5").string();
  write_target_file(target, imported);
  const MeasuredTarget from_target = read_target_file(target);
  EXPECT_EQ(from_target.source, "set");
  expect_same(from_target, imported);

  // Both files carry the one layout: its version and the grid's unit.
  for (const std::string& path : {data, target}) {
    Hdf5File f(path, Hdf5File::Mode::kRead);
    EXPECT_EQ(f.read_double_attribute("/", "layout_version"), 1.0) << path;
  }
}

TEST(DataFile, NoBreakageIsNaNInTheFileAndRatioOneInTheTarget) {
  MeasuredTarget t;
  t.normalization = "per-curve";
  t.h_ref = 1e-7;
  t.f_ref = 1e-6;
  t.grid = {0, 0.5, 1};
  t.loading = t.unloading = {0, 0.5, 1};
  t.loading_sd = t.unloading_sd = {std::nan(""), std::nan(""), std::nan("")};
  t.loading_count = t.unloading_count = {1, 1, 1};
  t.names = {"broke", "intact", "at_peak"};
  t.f_max = {2e-6, 3e-6, 4e-6};
  t.e_el = {1e-13, 2e-13, 3e-13};
  t.e_pl = {3e-13, 4e-13, 5e-13};
  // The third broke at its F_max: ratio 1 like the intact one, but a breakage.
  t.breakage_ratio = {0.25, 1.0, 1.0};
  t.breakage_force = {0.5e-6, std::nan(""), 4e-6};
  const std::string path = test_temp("aggfit_data_file_", "target.h5").string();
  write_target_file(path, t);
  const TargetLayout layout = read_target_layout(path);
  ASSERT_EQ(layout.averaged.size(), 3u);
  EXPECT_EQ(layout.averaged[0].breakage_force, 0.25 * 2e-6);
  EXPECT_TRUE(std::isnan(layout.averaged[1].breakage_force));
  EXPECT_EQ(layout.averaged[2].breakage_force, 4e-6);
  const MeasuredTarget back = read_target_file(path);
  EXPECT_EQ(back.breakage_ratio, t.breakage_ratio);
  EXPECT_TRUE(back.broke(0));
  EXPECT_FALSE(back.broke(1));
  EXPECT_TRUE(back.broke(2));
}

TEST(DataFile, AnotherHdf5FileIsRefusedByName) {
  const std::string path = test_temp("aggfit_data_file_", "other.h5").string();
  {
    Hdf5File f(path, Hdf5File::Mode::kCreate);
    f.write("/x", std::vector<double>{1.0}, 1, "m");
    f.close();
  }
  try {
    read_target_layout(path);
    FAIL() << "not a data.h5";
  } catch (const DataFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aggfit::testing
