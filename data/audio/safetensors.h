// The safetensors format (Hugging Face): an 8-byte little-endian header length, a JSON header
// {name: {dtype, shape, data_offsets}}, then the raw tensor bytes. Read directly in C++.
#pragma once

#include <ATen/core/Tensor.h>

#include <map>
#include <string>

namespace sa {

// Every tensor of the file as float32 (F32, F16, BF16 and F64 are converted). Throws
// InputError naming the file for a truncated file, a bad header or an unknown dtype.
std::map<std::string, at::Tensor> read_safetensors(const std::string& path);

// Writes float32 tensors (atomically); for tests and converted checkpoints.
void write_safetensors(const std::string& path, const std::map<std::string, at::Tensor>& tensors);

}  // namespace sa
