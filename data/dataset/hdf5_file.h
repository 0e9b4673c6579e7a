// A thin RAII layer over the HDF5 C API: files, groups, attributes, fixed and appendable
// datasets of float32 / int32 / uint8 / UTF-8 strings. Errors are InputError naming the file.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sa::h5 {

// Owns an hid_t and closes it with the right H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return id_; }
  void reset();

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

class File {
 public:
  // mode: 'w' create/truncate, 'r' read only.
  File(const std::string& path, char mode);
  hid_t id() const { return file_.id(); }
  const std::string& path() const { return path_; }

  void create_group(const std::string& name);
  bool exists(const std::string& name) const;

  void write_attr(const std::string& name, int64_t value);
  void write_attr(const std::string& name, const std::string& value);
  void write_attr(const std::string& name, const std::vector<std::string>& values);
  void write_attr(const std::string& name, const std::vector<int32_t>& values);
  // values: row-major with `dims`.
  void write_attr(const std::string& name, const std::vector<double>& values,
                  const std::vector<hsize_t>& dims);

  bool has_attr(const std::string& name) const;
  int64_t read_attr_int(const std::string& name) const;
  std::string read_attr_string(const std::string& name) const;
  std::vector<std::string> read_attr_strings(const std::string& name) const;
  std::vector<int32_t> read_attr_ints(const std::string& name) const;
  std::vector<double> read_attr_doubles(const std::string& name) const;

  void write(const std::string& name, const std::vector<float>& data,
             const std::vector<hsize_t>& dims);
  std::vector<hsize_t> dims(const std::string& name) const;
  // The dataset's element class ("float", "integer", "string", "other").
  std::string element_class(const std::string& name) const;
  std::vector<float> read_floats(const std::string& name) const;
  // Rows [start, start + count) of a dataset whose first axis indexes rows.
  std::vector<float> read_float_rows(const std::string& name, hsize_t start, hsize_t count) const;
  std::vector<int32_t> read_ints(const std::string& name) const;
  std::vector<uint8_t> read_bytes(const std::string& name) const;
  std::vector<std::string> read_strings(const std::string& name) const;

  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::string path_;
  Handle file_;
};

enum class Type { kFloat32, kInt32, kUint8, kString };

// A dataset that grows along its first axis; `row_dims` are the other axes.
class AppendableDataset {
 public:
  AppendableDataset(File& file, const std::string& name, Type type, std::vector<hsize_t> row_dims,
                    hsize_t chunk_rows = 64);
  // Appends `rows` rows from `data` (row-major; const char* strings for kString).
  void append(const void* data, hsize_t rows);
  hsize_t rows() const { return rows_; }

 private:
  File& file_;
  std::string name_;
  Type type_;
  std::vector<hsize_t> row_dims_;
  hsize_t rows_ = 0;
  Handle dataset_;
  Handle mem_type_;
};

}  // namespace sa::h5
