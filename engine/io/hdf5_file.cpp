#include "engine/io/hdf5_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "engine/core/errors.hpp"
#include "engine/core/provenance.hpp"
#include "engine/core/version.hpp"
#include "engine/io/durable_file.hpp"

namespace aggfit {
namespace {

// Writing happens in memory (see the header): a failure there is a bad name or shape, an
// output error all the same. Reading failures are the input file's.
[[noreturn]] void fail_write(const std::string& file, const std::string& what) {
  throw IoError(file + ": HDF5: " + what);
}
[[noreturn]] void fail_read(const std::string& file, const std::string& what) {
  throw DataFormatError(file + ": HDF5: " + what);
}

// Closes an HDF5 handle with the given close function on scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// Bob Jenkins' lookup3 hash (hashlittle, byte by byte), HDF5's metadata checksum.
std::uint32_t lookup3(const unsigned char* k, std::size_t length, std::uint32_t initval) {
  auto rot = [](std::uint32_t x, int r) { return (x << r) | (x >> (32 - r)); };
  auto word = [&](const unsigned char* p, std::size_t n) {
    std::uint32_t w = 0;
    for (std::size_t i = 0; i < n && i < 4; ++i) w += static_cast<std::uint32_t>(p[i]) << (8 * i);
    return w;
  };
  std::uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + static_cast<std::uint32_t>(length) + initval;
  while (length > 12) {
    a += word(k, 4);
    b += word(k + 4, 4);
    c += word(k + 8, 4);
    a -= c, a ^= rot(c, 4), c += b;
    b -= a, b ^= rot(a, 6), a += c;
    c -= b, c ^= rot(b, 8), b += a;
    a -= c, a ^= rot(c, 16), c += b;
    b -= a, b ^= rot(a, 19), a += c;
    c -= b, c ^= rot(b, 4), b += a;
    length -= 12;
    k += 12;
  }
  if (length == 0) return c;
  a += word(k, std::min<std::size_t>(length, 4));
  if (length > 4) b += word(k + 4, std::min<std::size_t>(length - 4, 4));
  if (length > 8) c += word(k + 8, length - 8);
  c ^= b, c -= rot(b, 14);
  a ^= c, a -= rot(c, 11);
  b ^= a, b -= rot(a, 25);
  c ^= b, c -= rot(b, 16);
  a ^= c, a -= rot(c, 4);
  b ^= a, b -= rot(a, 14);
  c ^= b, c -= rot(b, 24);
  return c;
}

// HDF5 1.10's H5Fget_file_image clears the superblock's "open for writing" flags in the image
// of a version 2/3 superblock but keeps the checksum of the flagged one (the image then fails
// to open: "incorrect metadata checksum"). The checksum is recomputed here.
void fix_superblock_checksum(std::string& image) {
  if (image.size() < 12 || image.compare(0, 8, "\x89HDF\r\n\x1a\n") != 0) return;
  const unsigned version = static_cast<unsigned char>(image[8]);
  if (version != 2 && version != 3) return;
  const std::size_t offsets = static_cast<unsigned char>(image[9]);
  const std::size_t at = 12 + 4 * offsets;
  if (image.size() < at + 4) return;
  const std::uint32_t sum = lookup3(reinterpret_cast<const unsigned char*>(image.data()), at, 0);
  for (int i = 0; i < 4; ++i) image[at + i] = static_cast<char>((sum >> (8 * i)) & 0xffu);
}

// True if HDF5 opens the image (read-only, in memory): the file written is the file read.
bool image_opens(std::string& image) {
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  if (H5Pset_fapl_core(fapl.id, 1 << 20, 0) < 0 ||
      H5Pset_file_image(fapl.id, image.data(), image.size()) < 0)
    return false;
  const hid_t f = H5Fopen("aggfit-image-check", H5F_ACC_RDONLY, fapl.id);
  if (f < 0) return false;
  H5Fclose(f);
  return true;
}

}  // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode)
    : path_(path), create_(mode == Mode::kCreate) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions
  if (!create_) {
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0) fail_read(path, "cannot open file (missing, not HDF5, or damaged)");
    return;
  }
  // In memory (the core driver without a backing store), in the 1.8 format: object headers
  // with checksums. HDF5 1.8 and later read it (h5py, ParaView, MATLAB).
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  if (H5Pset_fapl_core(fapl.id, 1 << 20, 0) < 0 ||
      H5Pset_libver_bounds(fapl.id, H5F_LIBVER_V18, H5F_LIBVER_LATEST) < 0)
    fail_write(path, "cannot set up the file");
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
  if (file_ < 0) fail_write(path, "cannot create file");
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));  // created and not closed: discarded
}

void Hdf5File::close() {
  if (file_ < 0) return;
  // Every file aggfit writes says which aggfit wrote it, and from which config.
  if (create_ && !has_attribute("/", "aggfit_version"))
    write_attribute("/", "aggfit_version", version());
  if (create_ && !config_hash().empty() && !has_attribute("/", "config_hash"))
    write_attribute("/", "config_hash", config_hash());
  const hid_t f = static_cast<hid_t>(file_);
  file_ = -1;
  if (!create_) {
    H5Fclose(f);
    return;
  }
  std::string image;
  const bool ok = [&] {
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) return false;
    const ssize_t n = H5Fget_file_image(f, nullptr, 0);
    if (n <= 0) return false;
    image.resize(static_cast<std::size_t>(n));
    return H5Fget_file_image(f, image.data(), image.size()) == n;
  }();
  H5Fclose(f);  // memory only: cannot fail on the disk
  if (ok) fix_superblock_checksum(image);
  if (!ok || !image_opens(image)) fail_write(path_, "cannot finish the file image");
  write_file_atomically(path_, image);
}

void Hdf5File::create_group(const std::string& path) {
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle g{H5Gcreate2(static_cast<hid_t>(file_), path.c_str(), lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
           H5Gclose};
  if (g.id < 0) fail_write(path_, "cannot create group " + path);
}

static void write_raw(const std::string& file, hid_t loc, const std::string& path, hid_t type,
                      const void* data, std::size_t rows, std::size_t cols, bool matrix = false) {
  hsize_t dims[2] = {rows, cols};
  const int rank = cols == 1 && !matrix ? 1 : 2;
  Handle space{H5Screate_simple(rank, dims, nullptr), H5Sclose};
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  // Fletcher32 needs chunks: whole rows, at most 16 MiB a chunk (the limit is 4 GiB).
  Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  if (rows * cols > 0) {
    const std::size_t row_bytes = 8 * cols;
    hsize_t chunk[2] = {
        std::max<std::size_t>(1, std::min(rows, (std::size_t{16} << 20) / row_bytes)), cols};
    if (H5Pset_chunk(dcpl.id, rank, chunk) < 0 || H5Pset_fletcher32(dcpl.id) < 0)
      fail_write(file, "cannot set up dataset " + path);
  }
  Handle ds{H5Dcreate2(loc, path.c_str(), type, space.id, lcpl.id, dcpl.id, H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail_write(file, "cannot create dataset " + path);
  if (rows * cols > 0 && H5Dwrite(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail_write(file, "cannot write dataset " + path);
}

void Hdf5File::write(const std::string& path, const std::vector<double>& data, std::size_t cols,
                     const std::string& unit) {
  if (cols == 0 || data.size() % cols != 0) fail_write(path_, "bad shape for " + path);
  write_raw(path_, static_cast<hid_t>(file_), path, H5T_NATIVE_DOUBLE, data.data(),
            data.size() / cols, cols);
  write_attribute(path, "unit", unit);
}

void Hdf5File::write(const std::string& path, const std::vector<std::int64_t>& data,
                     std::size_t cols, const std::string& unit) {
  if (cols == 0 || data.size() % cols != 0) fail_write(path_, "bad shape for " + path);
  write_raw(path_, static_cast<hid_t>(file_), path, H5T_NATIVE_INT64, data.data(),
            data.size() / cols, cols);
  write_attribute(path, "unit", unit);
}

void Hdf5File::write_matrix(const std::string& path, const std::vector<std::int64_t>& data,
                            std::size_t cols, const std::string& unit) {
  if (cols == 0 || data.size() % cols != 0) fail_write(path_, "bad shape for " + path);
  write_raw(path_, static_cast<hid_t>(file_), path, H5T_NATIVE_INT64, data.data(),
            data.size() / cols, cols, true);
  write_attribute(path, "unit", unit);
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
  write_attribute(path, "unit", unit);
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name, double value,
                               const std::string& unit) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{H5Acreate_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(),
                             H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, H5T_NATIVE_DOUBLE, &value) < 0)
    fail_write(path_, "cannot write attribute " + object + "@" + name);
  write_attribute(object, name + "_unit", unit);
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
    fail_write(path_, "cannot write attribute " + object + "@" + name);
}

double Hdf5File::read_double_attribute(const std::string& object, const std::string& name) const {
  Handle a{H5Aopen_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(), H5P_DEFAULT,
                           H5P_DEFAULT),
           H5Aclose};
  double v = 0;
  if (a.id < 0 || H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0)
    fail_read(path_, "no numeric attribute " + object + "@" + name);
  return v;
}

std::string Hdf5File::read_string_attribute(const std::string& object,
                                            const std::string& name) const {
  Handle a{H5Aopen_by_name(static_cast<hid_t>(file_), object.c_str(), name.c_str(), H5P_DEFAULT,
                           H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0) fail_read(path_, "no attribute " + object + "@" + name);
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) > 0)
    fail_read(path_, "attribute " + object + "@" + name + " is not a fixed-length string");
  std::string v(H5Tget_size(type.id), '\0');
  if (H5Aread(a.id, type.id, v.data()) < 0) fail_read(path_, "cannot read " + object + "@" + name);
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
  if (ds.id < 0) fail_read(path_, "no dataset " + path);
  Handle space{H5Dget_space(ds.id), H5Sclose};
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) fail_read(path_, "dataset " + path + " is not 1-D or 2-D");
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  if (rank == 1) dims[1] = 1;
  std::vector<double> out(dims[0] * dims[1]);
  if (!out.empty() &&
      H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail_read(path_, "cannot read " + path + " (damaged: its checksum does not match?)");
  if (cols) *cols = dims[1];
  return out;
}

std::vector<std::int64_t> Hdf5File::read_integers(const std::string& path) const {
  Handle ds{H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail_read(path_, "no dataset " + path);
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  std::vector<std::int64_t> out(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(ds.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail_read(path_, "cannot read " + path + " (damaged: its checksum does not match?)");
  return out;
}

}  // namespace aggfit
