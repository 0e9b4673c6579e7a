// NumPy's .npy arrays and .npz archives (a zip of .npy files), read and written without Python:
// the archive through libzip (Debian's libzip-dev), the array by the .npy format's documented
// header (numpy.lib.format: the magic "\x93NUMPY", a version, a little-endian header length,
// a Python dict literal with 'descr', 'fortran_order' and 'shape', then the raw data). Numbers
// and booleans of any width and byte order, and Unicode or byte strings; object arrays (which
// numpy pickles) are refused, never unpickled.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sa {

struct NpyArray {
  std::string descr;                 // numpy's dtype: '<f4', '<f8', '<i8', '|b1', '<U6', '|S4', ...
  std::vector<int64_t> shape;        // () for a scalar
  std::vector<double> values;        // a number or boolean array's values, C order
  std::vector<std::string> strings;  // a string array's values, C order
  bool is_string() const { return !descr.empty() && (descr[1] == 'U' || descr[1] == 'S'); }
  int64_t size() const;  // the product of the shape (1 for a scalar)
};

// `bytes`: one .npy file's contents; `what` names it in errors (InputError: "what: ...").
NpyArray parse_npy(const std::string& bytes, const std::string& what);

// The .npy bytes of `a`: float64 ('<f8') for numbers, '<U' for strings, version 1.0.
std::string npy_bytes(const NpyArray& a);

// Every array of an .npz, by its name without ".npy". InputError naming the file (and the
// array) for a file that is not a zip, an entry that is not an .npy, or an object array.
std::map<std::string, NpyArray> read_npz(const std::string& path);

// Writes the arrays as an .npz (deflated, as numpy.savez_compressed), through a temporary file
// renamed into place.
void write_npz(const std::string& path, const std::map<std::string, NpyArray>& arrays);

// A float64 array of `shape` from values in C order.
NpyArray npy_array(std::vector<int64_t> shape, std::vector<double> values);
NpyArray npy_string(const std::string& s);  // a 0-d Unicode array

}  // namespace sa
