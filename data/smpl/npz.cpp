#include "data/smpl/npz.h"

#include <fmt/format.h>
#include <zip.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/errors.h"

namespace sa {
namespace {

// The value of `key` in the header's dict literal: the text from after "'key':" to the next
// top-level ',' or '}'.
std::string header_field(const std::string& header, const std::string& key,
                         const std::string& what) {
  const size_t at = header.find("'" + key + "'");
  if (at == std::string::npos)
    throw InputError(fmt::format("{}: not an .npy array: its header has no '{}'", what, key));
  size_t p = header.find(':', at) + 1;
  while (p < header.size() && header[p] == ' ') ++p;
  int depth = 0;
  size_t end = p;
  for (; end < header.size(); ++end) {
    const char c = header[end];
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
    if (depth == 0 && (c == ',' || c == '}')) break;
    if (depth < 0) break;
  }
  return header.substr(p, end - p + (header[end] == ')' ? 1 : 0));
}

std::vector<int64_t> parse_shape(std::string s, const std::string& what) {
  std::vector<int64_t> shape;
  s.erase(
      std::remove_if(s.begin(), s.end(), [](char c) { return c == '(' || c == ')' || c == ' '; }),
      s.end());
  size_t p = 0;
  while (p < s.size()) {
    const size_t comma = s.find(',', p);
    const std::string part =
        s.substr(p, comma == std::string::npos ? std::string::npos : comma - p);
    if (!part.empty()) {
      try {
        shape.push_back(std::stoll(part));
      } catch (const std::exception&) {
        throw InputError(
            fmt::format("{}: the .npy shape '{}' is not a tuple of integers", what, s));
      }
    }
    if (comma == std::string::npos) break;
    p = comma + 1;
  }
  return shape;
}

// Reads `n` bytes at `p` as an element of `kind` and `width`, byte order `order`.
double number_at(const char* p, char kind, int width, bool swap) {
  unsigned char b[8];
  std::memcpy(b, p, width);
  if (swap) std::reverse(b, b + width);
  switch (kind) {
    case 'f': {
      if (width == 4) {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
    case 'i': {
      int64_t v = 0;
      std::memcpy(&v, b, width);
      if (width < 8 && (b[width - 1] & 0x80)) v |= ~((int64_t(1) << (8 * width)) - 1);
      return static_cast<double>(v);
    }
    default: {  // 'u', 'b'
      uint64_t v = 0;
      std::memcpy(&v, b, width);
      return static_cast<double>(v);
    }
  }
}

// Where an .npy file's header starts and how long it is (format versions 1-3).
std::pair<size_t, size_t> npy_header_span(const std::string& bytes, const std::string& what) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0)
    throw InputError(fmt::format("{}: not an .npy array (no \\x93NUMPY magic)", what));
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0, start = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw InputError(fmt::format("{}: a truncated .npy header", what));
    for (int k = 0; k < 4; ++k)
      header_len |= size_t(static_cast<unsigned char>(bytes[8 + k])) << (8 * k);
    start = 12;
  } else {
    throw InputError(
        fmt::format("{}: .npy format version {} is not one this reads (1-3)", what, major));
  }
  if (start + header_len > bytes.size())
    throw InputError(fmt::format("{}: a truncated .npy header", what));
  return {start, header_len};
}

// One element of a `<U` (UTF-32) or `|S` (bytes) array, up to its first NUL; characters
// outside ASCII read as '?'.
std::string npy_string(const char* e, char kind, int width, bool swap) {
  std::string s;
  for (int c = 0; c < width; ++c) {
    uint32_t code = 0;
    if (kind == 'U') {
      unsigned char b[4];
      std::memcpy(b, e + 4 * c, 4);
      if (swap) std::reverse(b, b + 4);
      code = b[0] | (b[1] << 8) | (b[2] << 16) | (uint32_t(b[3]) << 24);
    } else {
      code = static_cast<unsigned char>(e[c]);
    }
    if (code == 0) break;
    s += code < 0x80 ? static_cast<char>(code) : '?';
  }
  return s;
}

}  // namespace

int64_t NpyArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

NpyArray parse_npy(const std::string& bytes, const std::string& what) {
  const auto [start, header_len] = npy_header_span(bytes, what);
  const std::string header = bytes.substr(start, header_len);
  NpyArray a;
  std::string descr = header_field(header, "descr", what);
  if (descr.size() < 2 || (descr.front() != '\'' && descr.front() != '"'))
    throw InputError(
        fmt::format("{}: a structured dtype ({}) is not an array this reads", what, descr));
  a.descr = descr.substr(1, descr.size() - 2);
  const std::string fortran = header_field(header, "fortran_order", what);
  a.shape = parse_shape(header_field(header, "shape", what), what);
  if (a.descr.size() < 2)
    throw InputError(fmt::format("{}: the dtype '{}' is not one this reads", what, a.descr));
  const char order = a.descr[0], kind = a.descr[1];
  if (kind == 'O')
    throw InputError(fmt::format(
        "{}: an object array (dtype '{}'), which numpy pickles: refused, never unpickled", what,
        a.descr));
  int width = 0;
  try {
    width = std::stoi(a.descr.substr(2));
  } catch (const std::exception&) {
    throw InputError(fmt::format("{}: the dtype '{}' is not one this reads", what, a.descr));
  }
  const bool swap = order == '>';
  const int64_t n = a.size();
  const int item = kind == 'U' ? 4 * width : width;
  if (!(kind == 'f' && (width == 4 || width == 8)) &&
      !((kind == 'i' || kind == 'u') && (width == 1 || width == 2 || width == 4 || width == 8)) &&
      !(kind == 'b' && width == 1) && kind != 'U' && kind != 'S')
    throw InputError(fmt::format("{}: the dtype '{}' is not one this reads", what, a.descr));
  const size_t data = start + header_len;
  if (n < 0 || data + size_t(n) * size_t(item) > bytes.size())
    throw InputError(fmt::format("{}: {} values of {} bytes announced, {} bytes there", what, n,
                                 item, bytes.size() - data));
  // C order from Fortran order: index i of the C layout is the Fortran index of its reversed
  // subscripts.
  const bool reorder = fortran.find("True") != std::string::npos && a.shape.size() >= 2;
  std::vector<int64_t> sub(a.shape.size());
  auto source_index = [&](int64_t i) {
    if (!reorder) return i;
    int64_t f = 0, stride = 1, rest = i;
    for (size_t d = a.shape.size(); d-- > 0;) sub[d] = rest % a.shape[d], rest /= a.shape[d];
    for (size_t d = 0; d < a.shape.size(); ++d) f += sub[d] * stride, stride *= a.shape[d];
    return f;
  };
  const char* p = bytes.data() + data;
  if (kind == 'U' || kind == 'S') {
    for (int64_t i = 0; i < n; ++i)
      a.strings.push_back(npy_string(p + source_index(i) * item, kind, width, swap));
    return a;
  }
  a.values.resize(n);
  for (int64_t i = 0; i < n; ++i)
    a.values[i] = number_at(p + source_index(i) * width, kind, width, swap);
  return a;
}

std::string npy_bytes(const NpyArray& a) {
  // Python's tuple: (), (3,), (3, 4).
  std::string shape = "(";
  for (size_t d = 0; d < a.shape.size(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape[d]);
  shape += a.shape.size() == 1 ? ",)" : ")";
  size_t width = 0;
  for (const auto& s : a.strings) width = std::max(width, s.size());
  width = std::max<size_t>(width, 1);
  const std::string descr =
      a.is_string() || !a.strings.empty() ? fmt::format("<U{}", width) : "<f8";
  std::string header =
      fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", descr, shape);
  // Padded with spaces to a multiple of 64 bytes with the 10 before it, ending in a newline.
  while ((10 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += char(1), out += char(0);
  out += char(header.size() & 0xff), out += char((header.size() >> 8) & 0xff);
  out += header;
  if (descr[1] == 'U') {
    for (const auto& s : a.strings)
      for (size_t c = 0; c < width; ++c) {
        const uint32_t code = c < s.size() ? static_cast<unsigned char>(s[c]) : 0;
        for (int k = 0; k < 4; ++k) out += char((code >> (8 * k)) & 0xff);
      }
  } else {
    for (double v : a.values) out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  return out;
}

std::map<std::string, NpyArray> read_npz(const std::string& path) {
  int err = 0;
  std::unique_ptr<zip_t, decltype(&zip_discard)> za(zip_open(path.c_str(), ZIP_RDONLY, &err),
                                                    zip_discard);
  if (!za) {
    zip_error_t e;
    zip_error_init_with_code(&e, err);
    const std::string why = zip_error_strerror(&e);
    zip_error_fini(&e);
    throw InputError(fmt::format("{}: not an .npz archive ({})", path, why));
  }
  std::map<std::string, NpyArray> out;
  const zip_int64_t n = zip_get_num_entries(za.get(), 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    if (zip_stat_index(za.get(), i, 0, &st) != 0) continue;
    std::string name = st.name;
    if (name.size() < 4 || name.compare(name.size() - 4, 4, ".npy") != 0)
      throw InputError(fmt::format("{}: the entry '{}' is not an .npy array", path, name));
    std::string bytes(st.size, '\0');
    zip_file_t* f = zip_fopen_index(za.get(), i, 0);
    if (!f) throw InputError(fmt::format("{}: '{}' could not be opened", path, name));
    const zip_int64_t got = zip_fread(f, bytes.data(), st.size);
    zip_fclose(f);
    if (got != static_cast<zip_int64_t>(st.size))
      throw InputError(
          fmt::format("{}: '{}' is truncated ({} of {} bytes)", path, name, got, st.size));
    name.resize(name.size() - 4);
    out[name] = parse_npy(bytes, path + ": " + name);
  }
  return out;
}

void write_npz(const std::string& path, const std::map<std::string, NpyArray>& arrays) {
  const std::string tmp = path + ".part";
  std::filesystem::remove(tmp);
  int err = 0;
  zip_t* za = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!za) throw InputError(fmt::format("{}: cannot be written (libzip error {})", tmp, err));
  std::vector<std::string> buffers;  // alive until zip_close reads them
  buffers.reserve(arrays.size());
  for (const auto& [name, a] : arrays) {
    buffers.push_back(npy_bytes(a));
    zip_source_t* src = zip_source_buffer(za, buffers.back().data(), buffers.back().size(), 0);
    const zip_int64_t idx =
        src ? zip_file_add(za, (name + ".npy").c_str(), src, ZIP_FL_OVERWRITE) : -1;
    if (idx < 0) {
      if (src) zip_source_free(src);
      zip_discard(za);
      std::filesystem::remove(tmp);
      throw InputError(fmt::format("{}: '{}' could not be added", path, name));
    }
    zip_set_file_compression(za, idx, ZIP_CM_DEFLATE, 0);
  }
  if (zip_close(za) != 0) {
    const std::string why = zip_strerror(za);
    zip_discard(za);
    std::filesystem::remove(tmp);
    throw InputError(fmt::format("{}: cannot be written ({})", path, why));
  }
  std::filesystem::rename(tmp, path);
}

NpyArray npy_array(std::vector<int64_t> shape, std::vector<double> values) {
  NpyArray a;
  a.descr = "<f8";
  a.shape = std::move(shape);
  a.values = std::move(values);
  return a;
}

NpyArray npy_string(const std::string& s) {
  NpyArray a;
  a.descr = fmt::format("<U{}", std::max<size_t>(1, s.size()));
  a.strings = {s};
  return a;
}

}  // namespace sa
