// A thin RAII layer over the HDF5 C API for what aggfit writes and reads: groups, 1-D and 2-D
// double and integer datasets, and scalar attributes. HDF5 headers stay inside hdf5_file.cpp.
//
// A file being created lives in memory until close(), which writes it to disk in one checked,
// synced, atomic replacement (engine/io/durable_file.hpp): HDF5 itself never touches the disk
// on the write path, so a full disk is an IoError from close() and never a half-written file
// under the final name. A created file that is not closed (an exception on the way) is
// discarded. Every dataset carries HDF5's Fletcher32 checksum and the object headers theirs
// (the 1.8 file format), so a damaged file fails to read instead of reading other numbers.
// Errors throw: IoError while writing, DataFormatError while reading, naming file and object.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

class Hdf5File {
 public:
  enum class Mode { kCreate, kRead };
  Hdf5File(const std::string& path, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  // Created files: writes the file to its path (throws IoError; the path keeps what it had).
  // Read files: closes. Called once; the destructor of a created file not closed discards it.
  void close();

  // Creates a group (and its parents), e.g. "/series".
  void create_group(const std::string& path);
  // Every dataset and every numeric attribute carries its unit (docs/file-formats.md): a
  // dataset as its attribute `unit`, a numeric attribute `name` as the string attribute
  // `name_unit` beside it. "1" is dimensionless (counts, indices, flags, ratios); a normalized
  // quantity names its scale ("F / F_max", "h_ref F_ref").
  //
  // rows x cols, row-major. cols == 1 writes a 1-D dataset.
  void write(const std::string& path, const std::vector<double>& data, std::size_t cols,
             const std::string& unit);
  void write(const std::string& path, const std::vector<std::int64_t>& data, std::size_t cols = 1,
             const std::string& unit = "1");
  // Always rows x cols, also for one column (XDMF connectivity, which readers want 2-D).
  void write_matrix(const std::string& path, const std::vector<std::int64_t>& data,
                    std::size_t cols, const std::string& unit = "1");
  void write(const std::string& path, const std::vector<Vec3>& data, const std::string& unit);
  void write_attribute(const std::string& object, const std::string& name, double value,
                       const std::string& unit);
  void write_attribute(const std::string& object, const std::string& name,
                       const std::string& value);

  std::vector<double> read_doubles(const std::string& path, std::size_t* cols = nullptr) const;
  std::vector<std::int64_t> read_integers(const std::string& path) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  bool exists(const std::string& path) const;

 private:
  std::string path_;
  std::int64_t file_ = -1;  // hid_t
  bool create_ = false;
};

}  // namespace aggfit
