// The denoiser's matrix products on the CPU, faster than LibTorch's default path and with the
// same mathematics (results agree to float rounding: tests/model/cpu_kernels_test.cpp). CUDA
// tensors and other dtypes take LibTorch's own path, and so does dense() in a LibTorch built
// without MKL-DNN.
//
// - dense(): the Linear layers through oneDNN (LibTorch's bundled MKL-DNN) instead of the BLAS:
//   measured here at 2 threads, a [300, 1280] x [1280, 5120] layer runs at 280 GFLOP/s forward
//   and 340 backward to its input against OpenBLAS's 160. The weight gradient stays on the BLAS
//   (oneDNN's ran at 35).
// - batched_matmul(): attention's many small products ([150, 32] x [32, 150] per batch entry
//   and head) split over the threads, one single-threaded BLAS call each, where at::bmm loops
//   over them one after another and splits each tiny product over the threads.
#pragma once

#include <torch/nn/modules/linear.h>

namespace sa {

// layer(x) for x [..., in] -> [..., out].
torch::Tensor dense(const torch::nn::Linear& layer, const torch::Tensor& x);

// a [..., m, k] x b [..., k, n] -> [..., m, n] (the same leading sizes, no broadcasting).
torch::Tensor batched_matmul(const torch::Tensor& a, const torch::Tensor& b);

// Whether dense() and batched_matmul() may take their fast paths (default true); returns the
// previous setting. For tests and benches that compare both paths.
bool set_cpu_kernels(bool enabled);

}  // namespace sa
