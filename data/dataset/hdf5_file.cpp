#include "data/dataset/hdf5_file.h"

#include <fmt/format.h>

#include "core/errors.h"

namespace sa::h5 {
namespace {

Handle string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return Handle(t, H5Tclose);
}

hid_t native(Type t) {
  switch (t) {
    case Type::kFloat32:
      return H5T_NATIVE_FLOAT;
    case Type::kInt32:
      return H5T_NATIVE_INT32;
    case Type::kUint8:
      return H5T_NATIVE_UINT8;
    case Type::kString:
      break;
  }
  return -1;
}

// Silences HDF5's own error stack printing; failures are reported by File::fail.
struct QuietErrors {
  QuietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

File::File(const std::string& path, char mode) : path_(path) {
  static QuietErrors quiet;
  hid_t id = mode == 'w' ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)
                         : H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    throw InputError(fmt::format("{}: cannot {} HDF5 file", path, mode == 'w' ? "create" : "open"));
  }
  file_ = Handle(id, H5Fclose);
}

void File::fail(const std::string& what) const {
  throw InputError(fmt::format("{}: {}", path_, what));
}

void File::create_group(const std::string& name) {
  hid_t g = H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) fail("cannot create group " + name);
  H5Gclose(g);
}

bool File::exists(const std::string& name) const {
  return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0;
}

namespace {

void write_attr_raw(const File& f, const std::string& name, hid_t type,
                    const std::vector<hsize_t>& dims, const void* data) {
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
               H5Sclose);
  Handle attr(H5Acreate2(f.id(), name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (attr.id() < 0 || H5Awrite(attr.id(), type, data) < 0)
    f.fail("cannot write attribute " + name);
}

Handle open_attr(const File& f, const std::string& name) {
  if (H5Aexists(f.id(), name.c_str()) <= 0) f.fail("missing attribute '" + name + "'");
  return Handle(H5Aopen(f.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
}

hssize_t attr_points(const Handle& attr) {
  Handle space(H5Aget_space(attr.id()), H5Sclose);
  return H5Sget_simple_extent_npoints(space.id());
}

}  // namespace

void File::write_attr(const std::string& name, int64_t value) {
  write_attr_raw(*this, name, H5T_NATIVE_INT64, {}, &value);
}

void File::write_attr(const std::string& name, const std::string& value) {
  Handle t = string_type();
  const char* p = value.c_str();
  write_attr_raw(*this, name, t.id(), {}, &p);
}

void File::write_attr(const std::string& name, const std::vector<std::string>& values) {
  Handle t = string_type();
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  write_attr_raw(*this, name, t.id(), {values.size()}, p.data());
}

void File::write_attr(const std::string& name, const std::vector<int32_t>& values) {
  write_attr_raw(*this, name, H5T_NATIVE_INT32, {values.size()}, values.data());
}

void File::write_attr(const std::string& name, const std::vector<double>& values,
                      const std::vector<hsize_t>& dims) {
  write_attr_raw(*this, name, H5T_NATIVE_DOUBLE, dims, values.data());
}

int64_t File::read_attr_int(const std::string& name) const {
  Handle a = open_attr(*this, name);
  int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) fail("cannot read attribute " + name);
  return v;
}

std::vector<std::string> File::read_attr_strings(const std::string& name) const {
  Handle a = open_attr(*this, name);
  hssize_t n = attr_points(a);
  std::vector<char*> p(static_cast<size_t>(n));
  Handle t = string_type();
  if (H5Aread(a.id(), t.id(), p.data()) < 0) fail("cannot read attribute " + name);
  std::vector<std::string> out(p.begin(), p.end());
  Handle space(H5Aget_space(a.id()), H5Sclose);
  H5Dvlen_reclaim(t.id(), space.id(), H5P_DEFAULT, p.data());
  return out;
}

bool File::has_attr(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

std::string File::read_attr_string(const std::string& name) const {
  auto v = read_attr_strings(name);
  return v.empty() ? "" : v[0];
}

std::vector<int32_t> File::read_attr_ints(const std::string& name) const {
  Handle a = open_attr(*this, name);
  std::vector<int32_t> v(static_cast<size_t>(attr_points(a)));
  if (H5Aread(a.id(), H5T_NATIVE_INT32, v.data()) < 0) fail("cannot read attribute " + name);
  return v;
}

std::vector<double> File::read_attr_doubles(const std::string& name) const {
  Handle a = open_attr(*this, name);
  std::vector<double> v(static_cast<size_t>(attr_points(a)));
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, v.data()) < 0) fail("cannot read attribute " + name);
  return v;
}

void File::write(const std::string& name, const std::vector<float>& data,
                 const std::vector<hsize_t>& dims) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle ds(H5Dcreate2(id(), name.c_str(), H5T_IEEE_F32LE, space.id(), H5P_DEFAULT, H5P_DEFAULT,
                       H5P_DEFAULT),
            H5Dclose);
  if (ds.id() < 0 ||
      H5Dwrite(ds.id(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
    fail("cannot write dataset " + name);
  }
}

std::vector<hsize_t> File::dims(const std::string& name) const {
  if (!exists(name)) fail("missing dataset '" + name + "'");
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id() < 0) fail("'" + name + "' is not a dataset");
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> d(static_cast<size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  return d;
}

std::string File::element_class(const std::string& name) const {
  if (!exists(name)) fail("missing dataset '" + name + "'");
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id() < 0) fail("'" + name + "' is not a dataset");
  Handle type(H5Dget_type(ds.id()), H5Tclose);
  switch (H5Tget_class(type.id())) {
    case H5T_FLOAT:
      return "float";
    case H5T_INTEGER:
      return "integer";
    case H5T_STRING:
      return "string";
    default:
      return "other";
  }
}

namespace {

size_t product(const std::vector<hsize_t>& d, size_t from = 0) {
  size_t n = 1;
  for (size_t i = from; i < d.size(); ++i) n *= d[i];
  return n;
}

template <typename T>
std::vector<T> read_all(const File& f, const std::string& name, hid_t type) {
  std::vector<T> v(product(f.dims(name)));
  Handle ds(H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (H5Dread(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    f.fail("cannot read dataset " + name);
  }
  return v;
}

}  // namespace

std::vector<float> File::read_floats(const std::string& name) const {
  return read_all<float>(*this, name, H5T_NATIVE_FLOAT);
}
std::vector<int32_t> File::read_ints(const std::string& name) const {
  return read_all<int32_t>(*this, name, H5T_NATIVE_INT32);
}
std::vector<uint8_t> File::read_bytes(const std::string& name) const {
  return read_all<uint8_t>(*this, name, H5T_NATIVE_UINT8);
}

std::vector<float> File::read_float_rows(const std::string& name, hsize_t start,
                                         hsize_t count) const {
  std::vector<hsize_t> d = dims(name);
  if (d.empty() || start + count > d[0])
    fail(fmt::format("rows [{}, {}) outside '{}'", start, start + count, name));
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle file_space(H5Dget_space(ds.id()), H5Sclose);
  std::vector<hsize_t> offset(d.size(), 0), shape = d;
  offset[0] = start;
  shape[0] = count;
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, offset.data(), nullptr, shape.data(),
                      nullptr);
  Handle mem_space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
                   H5Sclose);
  std::vector<float> v(product(shape));
  if (H5Dread(ds.id(), H5T_NATIVE_FLOAT, mem_space.id(), file_space.id(), H5P_DEFAULT, v.data()) <
      0) {
    fail("cannot read dataset " + name);
  }
  return v;
}

std::vector<std::string> File::read_strings(const std::string& name) const {
  std::vector<hsize_t> d = dims(name);
  std::vector<char*> p(product(d));
  Handle t = string_type();
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (H5Dread(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0) {
    fail("cannot read dataset " + name);
  }
  std::vector<std::string> out;
  for (char* s : p) out.emplace_back(s ? s : "");
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  H5Dvlen_reclaim(t.id(), space.id(), H5P_DEFAULT, p.data());
  return out;
}

AppendableDataset::AppendableDataset(File& file, const std::string& name, Type type,
                                     std::vector<hsize_t> row_dims, hsize_t chunk_rows)
    : file_(file), name_(name), type_(type), row_dims_(std::move(row_dims)) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{chunk_rows};
  for (hsize_t d : row_dims_) dims.push_back(d), max.push_back(d), chunk.push_back(d);
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()), H5Sclose);
  Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(props.id(), static_cast<int>(chunk.size()), chunk.data());
  if (type == Type::kString) {
    mem_type_ = string_type();
  }
  hid_t file_type = type == Type::kString    ? mem_type_.id()
                    : type == Type::kFloat32 ? H5T_IEEE_F32LE
                    : type == Type::kInt32   ? H5T_STD_I32LE
                                             : H5T_STD_U8LE;
  dataset_ = Handle(H5Dcreate2(file.id(), name.c_str(), file_type, space.id(), H5P_DEFAULT,
                               props.id(), H5P_DEFAULT),
                    H5Dclose);
  if (dataset_.id() < 0) file.fail("cannot create dataset " + name);
}

void AppendableDataset::append(const void* data, hsize_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> total{rows_ + rows}, offset{rows_}, shape{rows};
  for (hsize_t d : row_dims_) total.push_back(d), offset.push_back(0), shape.push_back(d);
  if (H5Dset_extent(dataset_.id(), total.data()) < 0) file_.fail("cannot extend " + name_);
  Handle file_space(H5Dget_space(dataset_.id()), H5Sclose);
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, offset.data(), nullptr, shape.data(),
                      nullptr);
  Handle mem_space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
                   H5Sclose);
  hid_t mem_type = type_ == Type::kString ? mem_type_.id() : native(type_);
  if (H5Dwrite(dataset_.id(), mem_type, mem_space.id(), file_space.id(), H5P_DEFAULT, data) < 0) {
    file_.fail("cannot write " + name_);
  }
  rows_ += rows;
}

}  // namespace sa::h5
