// A thin RAII layer over the HDF5 C API for what aggfit writes and reads: groups, 1-D and 2-D
// double and integer datasets, and scalar attributes. Errors throw std::runtime_error naming
// the file and object. HDF5 headers stay inside hdf5_file.cpp.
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

  // Creates a group (and its parents), e.g. "/series".
  void create_group(const std::string& path);
  // rows x cols, row-major. cols == 1 writes a 1-D dataset.
  void write(const std::string& path, const std::vector<double>& data, std::size_t cols = 1,
             const std::string& unit = "");
  void write(const std::string& path, const std::vector<std::int64_t>& data, std::size_t cols = 1);
  void write(const std::string& path, const std::vector<Vec3>& data, const std::string& unit = "");
  void write_attribute(const std::string& object, const std::string& name, double value);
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
};

}  // namespace aggfit
