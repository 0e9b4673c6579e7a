#include "data/audio/safetensors.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/fs_util.h"

namespace sa {

std::map<std::string, at::Tensor> read_safetensors(const std::string& path) {
  std::string bytes = read_file(path);
  auto fail = [&](const std::string& what) -> void {
    throw InputError(fmt::format("{}: not a valid safetensors file: {}", path, what));
  };
  if (bytes.size() < 8) fail("shorter than its 8-byte header length");
  uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i)
    header_len = (header_len << 8) | static_cast<unsigned char>(bytes[i]);
  if (header_len > bytes.size() - 8) fail(fmt::format("header length {} past the end", header_len));
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.substr(8, header_len));
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("header: ") + e.what());
  }
  const size_t data_start = 8 + header_len;
  std::map<std::string, at::Tensor> out;
  if (!header.is_object()) fail("header: expected a JSON object of tensors");
  const uint64_t data_bytes = bytes.size() - data_start;
  for (const auto& [name, info] : header.items()) {
    if (name == "__metadata__") continue;
    // Every declared field is checked before use: types, then sizes against the file.
    if (!info.is_object() || !info.contains("dtype") || !info["dtype"].is_string() ||
        !info.contains("shape") || !info["shape"].is_array() || !info.contains("data_offsets") ||
        !info["data_offsets"].is_array())
      fail(fmt::format("tensor '{}': expected {{dtype, shape, data_offsets}}", name));
    std::string dtype = info["dtype"].get<std::string>();
    std::vector<int64_t> shape;
    uint64_t numel = 1;
    for (const auto& d : info["shape"]) {
      if (!d.is_number_unsigned() || d.get<uint64_t>() > data_bytes)
        fail(fmt::format("tensor '{}': shape {} is not a list of sizes within the file", name,
                         info["shape"].dump().substr(0, 80)));
      shape.push_back(static_cast<int64_t>(d.get<uint64_t>()));
      numel = shape.back() == 0 ? 0 : (numel > data_bytes ? numel : numel * shape.back());
    }
    std::vector<uint64_t> offsets;
    for (const auto& o : info["data_offsets"])
      offsets.push_back(o.is_number_unsigned() ? o.get<uint64_t>() : UINT64_MAX);
    if (offsets.size() != 2 || offsets[1] < offsets[0] || offsets[1] > data_bytes) {
      fail(fmt::format("tensor '{}' has data offsets outside the file", name));
    }
    torch::ScalarType type;
    size_t elem;
    if (dtype == "F32") {
      type = torch::kFloat32, elem = 4;
    } else if (dtype == "F16") {
      type = torch::kFloat16, elem = 2;
    } else if (dtype == "BF16") {
      type = torch::kBFloat16, elem = 2;
    } else if (dtype == "F64") {
      type = torch::kFloat64, elem = 8;
    } else {
      fail(fmt::format("tensor '{}' has unsupported dtype '{}'", name, dtype));
      continue;
    }
    if (numel > data_bytes || numel * elem != offsets[1] - offsets[0]) {
      fail(fmt::format("tensor '{}' has {} bytes for shape of {} elements", name,
                       offsets[1] - offsets[0], numel));
    }
    auto t = torch::empty(shape, torch::TensorOptions().dtype(type));
    std::memcpy(t.data_ptr(), bytes.data() + data_start + offsets[0], numel * elem);
    out[name] = t.to(torch::kFloat32);
  }
  return out;
}

void write_safetensors(const std::string& path, const std::map<std::string, at::Tensor>& tensors) {
  nlohmann::json header = nlohmann::json::object();
  std::string data;
  for (const auto& [name, tensor] : tensors) {
    auto t = tensor.detach().to(torch::kCPU, torch::kFloat32).contiguous();
    size_t n = static_cast<size_t>(t.numel()) * 4;
    header[name] = {{"dtype", "F32"},
                    {"shape", t.sizes().vec()},
                    {"data_offsets", {data.size(), data.size() + n}}};
    data.append(static_cast<const char*>(t.data_ptr()), n);
  }
  std::string h = header.dump();
  while ((8 + h.size()) % 8) h.push_back(' ');
  std::string out(8, '\0');
  uint64_t len = h.size();
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((len >> (8 * i)) & 0xff);
  write_file_atomic(path, out + h + data);
}

}  // namespace sa
