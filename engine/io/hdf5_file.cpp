#include "engine/io/hdf5_file.hpp"

#include <hdf5.h>

#include <stdexcept>

namespace aggfit {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": HDF5: " + what);
}

// Closes an HDF5 handle with the given close function on scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

}  // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions
  file_ = mode == Mode::kCreate ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)
                                : H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) fail(path, mode == Mode::kCreate ? "cannot create file" : "cannot open file");
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

void Hdf5File::create_group(const std::string& path) {
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle g{H5Gcreate2(static_cast<hid_t>(file_), path.c_str(), lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
           H5Gclose};
  if (g.id < 0) fail(path_, "cannot create group " + path);
}

static void write_raw(const std::string& file, hid_t loc, const std::string& path, hid_t type,
                      const void* data, std::size_t rows, std::size_t cols) {
  hsize_t dims[2] = {rows, cols};
  Handle space{H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose};
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle ds{H5Dcreate2(loc, path.c_str(), type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
            H5Dclose};
  if (ds.id < 0) fail(file, "cannot create dataset " + path);
  if (rows * cols > 0 && H5Dwrite(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(file, "cannot write dataset " + path);
}

void Hdf5File::write(const std::string& path, const std::vector<double>& data, std::size_t cols,
                     const std::string& unit) {
  if (cols == 0 || data.size() % cols != 0) fail(path_, "bad shape for " + path);
  write_raw(path_, static_cast<hid_t>(file_), path, H5T_NATIVE_DOUBLE, data.data(),
            data.size() / cols, cols);
  if (!unit.empty()) write_attribute(path, "unit", unit);
}

void Hdf5File::write(const std::string& path, const std::vector<std::int64_t>& data,
                     std::size_t cols) {
  write_raw(path_, static_cast<hid_t>(file_), path, H5T_NATIVE_INT64, data.data(),
            data.size() / cols, cols);
}

void Hdf5File::write(const std::string& path, const std::vector<Vec3>& data,
                     const std::string& unit) {
  std::vector<double> flat;
  flat.reserve(3 * data.size());
  for (const Vec3& v : data) {
    flat.push_back(v.x);
    flat.push_back(v.y);
    flat.push_back(v.z);
  }
  write_raw(path_, static_cast<hid_t>(file_), path, H5T_NATIVE_DOUBLE, flat.data(), data.size(), 3);
  if (!unit.empty()) write_attribute(path, "unit", unit);
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name, double value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{H5Acreate_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(),
                             H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, H5T_NATIVE_DOUBLE, &value) < 0)
    fail(path_, "cannot write attribute " + object + "@" + name);
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name,
                               const std::string& value) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, value.empty() ? 1 : value.size());
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{H5Acreate_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(), type.id,
                             space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose};
  const char* data = value.empty() ? "" : value.c_str();
  if (a.id < 0 || H5Awrite(a.id, type.id, data) < 0)
    fail(path_, "cannot write attribute " + object + "@" + name);
}

double Hdf5File::read_double_attribute(const std::string& object, const std::string& name) const {
  Handle a{H5Aopen_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(), H5P_DEFAULT,
                           H5P_DEFAULT),
           H5Aclose};
  double v = 0;
  if (a.id < 0 || H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0)
    fail(path_, "no numeric attribute " + object + "@" + name);
  return v;
}

std::string Hdf5File::read_string_attribute(const std::string& object,
                                            const std::string& name) const {
  Handle a{H5Aopen_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(), H5P_DEFAULT,
                           H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0) fail(path_, "no attribute " + object + "@" + name);
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) > 0)
    fail(path_, "attribute " + object + "@" + name + " is not a fixed-length string");
  std::string v(H5Tget_size(type.id), '\0');
  if (H5Aread(a.id, type.id, v.data()) < 0) fail(path_, "cannot read " + object + "@" + name);
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return v;
}

bool Hdf5File::has_attribute(const std::string& object, const std::string& name) const {
  return H5Aexists_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(), H5P_DEFAULT) >
         0;
}

bool Hdf5File::exists(const std::string& path) const {
  return H5Lexists(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT) > 0;
}

std::vector<double> Hdf5File::read_doubles(const std::string& path, std::size_t* cols) const {
  Handle ds{H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail(path_, "no dataset " + path);
  Handle space{H5Dget_space(ds.id), H5Sclose};
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) fail(path_, "dataset " + path + " is not 1-D or 2-D");
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  if (rank == 1) dims[1] = 1;
  std::vector<double> out(dims[0] * dims[1]);
  if (!out.empty() &&
      H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(path_, "cannot read " + path);
  if (cols) *cols = dims[1];
  return out;
}

std::vector<std::int64_t> Hdf5File::read_integers(const std::string& path) const {
  Handle ds{H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail(path_, "no dataset " + path);
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  std::vector<std::int64_t> out(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(ds.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(path_, "cannot read " + path);
  return out;
}

}  // namespace aggfit
