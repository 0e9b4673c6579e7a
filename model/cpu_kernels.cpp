#include "model/cpu_kernels.h"

#include <torch/torch.h>

#include <ATen/ops/mkldnn_linear.h>
#include <ATen/ops/mkldnn_linear_backward_input.h>
#include <atomic>

namespace sa {
namespace {

std::atomic<bool> g_enabled{true};

// oneDNN's forward fell to a third of its speed once the weight passed 32 MiB ([7680, 1280]:
// 56 GFLOP/s against 264 at [6144, 1280]); larger weights go through in row blocks.
constexpr int64_t kMaxWeightElements = int64_t{8} << 20;

// Calls block(first_row, rows) over w's rows in blocks of at most kMaxWeightElements.
template <typename Block>
void in_row_blocks(const torch::Tensor& w, Block block) {
  const int64_t rows = std::max<int64_t>(1, kMaxWeightElements / std::max<int64_t>(1, w.size(1)));
  for (int64_t r = 0; r < w.size(0); r += rows) block(r, std::min(rows, w.size(0) - r));
}

torch::Tensor onednn_forward(const torch::Tensor& x2, const torch::Tensor& w,
                             const torch::Tensor& b) {
  const auto xm = x2.to_mkldnn();
  if (w.numel() <= kMaxWeightElements) return at::mkldnn_linear(xm, w, b).to_dense();
  std::vector<torch::Tensor> parts;
  in_row_blocks(w, [&](int64_t r, int64_t n) {
    parts.push_back(at::mkldnn_linear(xm, w.narrow(0, r, n), b.narrow(0, r, n)).to_dense());
  });
  return torch::cat(parts, 1);
}

class OneDnnLinear : public torch::autograd::Function<OneDnnLinear> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x2,
                               const torch::Tensor& w, const torch::Tensor& b) {
    ctx->save_for_backward({x2, w});
    return onednn_forward(x2, w, b);
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &x2 = saved[0], &w = saved[1];
    const torch::Tensor g = grads[0].contiguous();
    torch::Tensor gx, gw, gb;
    if (ctx->needs_input_grad(0))
      gx = at::mkldnn_linear_backward_input(x2.sizes(), g.to_mkldnn(), w).to_dense();
    if (ctx->needs_input_grad(1)) {
      // The BLAS slowed down as much for the largest weights' gradients ([7680, 1280] from 300
      // rows: 29 GFLOP/s, 160 at [3840, 1280]): the same row blocks as the forward.
      gw = torch::empty_like(w);
      in_row_blocks(w, [&](int64_t r, int64_t n) {
        auto block = gw.narrow(0, r, n);
        at::mm_out(block, g.narrow(1, r, n).t(), x2);
      });
    }
    if (ctx->needs_input_grad(2)) gb = g.sum(0);
    return {gx, gw, gb};
  }
};

bool onednn_usable(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  static const bool available = at::hasMKLDNN();
  return available && g_enabled.load(std::memory_order_relaxed) && b.defined() &&
         x.device().is_cpu() && w.device().is_cpu() && x.scalar_type() == torch::kFloat &&
         w.scalar_type() == torch::kFloat && b.scalar_type() == torch::kFloat && x.dim() >= 2 &&
         x.numel() > 0 && w.is_contiguous();
}

// out[i] = a[i] b[i] for a [N, m, k], b [N, k, n]; the N products shared among the threads.
torch::Tensor bmm_split(const torch::Tensor& a, const torch::Tensor& b) {
  auto out = torch::empty({a.size(0), a.size(1), b.size(2)}, a.options());
  at::parallel_for(0, a.size(0), 1, [&](int64_t begin, int64_t end) {
    // Inside a parallel region ATen and OpenMP OpenBLAS run single-threaded.
    for (int64_t i = begin; i < end; ++i) {
      auto o = out.select(0, i);
      at::mm_out(o, a.select(0, i), b.select(0, i));
    }
  });
  return out;
}

class SplitBmm : public torch::autograd::Function<SplitBmm> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& a,
                               const torch::Tensor& b) {
    ctx->save_for_backward({a, b});
    return bmm_split(a, b);
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &a = saved[0], &b = saved[1];
    const torch::Tensor& g = grads[0];
    torch::Tensor ga, gb;
    if (ctx->needs_input_grad(0)) ga = bmm_split(g, b.transpose(1, 2));
    if (ctx->needs_input_grad(1)) gb = bmm_split(a.transpose(1, 2), g);
    return {ga, gb};
  }
};

}  // namespace

torch::Tensor dense(const torch::nn::Linear& layer, const torch::Tensor& x) {
  const torch::Tensor &w = layer->weight, &b = layer->bias;
  if (!onednn_usable(x, w, b)) return torch::linear(x, w, b);
  const auto x2 = x.reshape({-1, x.size(-1)}).contiguous();
  const bool grad = torch::GradMode::is_enabled() &&
                    (x.requires_grad() || w.requires_grad() || b.requires_grad());
  auto y = grad ? OneDnnLinear::apply(x2, w, b) : onednn_forward(x2, w, b);
  auto shape = x.sizes().vec();
  shape.back() = w.size(0);
  return y.view(shape);
}

torch::Tensor batched_matmul(const torch::Tensor& a, const torch::Tensor& b) {
  TORCH_CHECK(a.dim() >= 3 && a.dim() == b.dim() &&
                  a.sizes().slice(0, a.dim() - 2) == b.sizes().slice(0, b.dim() - 2),
              "batched_matmul: ", a.sizes(), " and ", b.sizes(), " have different batch sizes");
  if (!g_enabled.load(std::memory_order_relaxed) || !a.device().is_cpu() ||
      a.scalar_type() != torch::kFloat || b.scalar_type() != torch::kFloat || a.numel() == 0 ||
      b.numel() == 0)
    return torch::matmul(a, b);
  const int64_t m = a.size(-2), k = a.size(-1), n = b.size(-1);
  const auto a3 = a.reshape({-1, m, k}), b3 = b.reshape({-1, k, n});
  const bool grad = torch::GradMode::is_enabled() && (a.requires_grad() || b.requires_grad());
  auto out = grad ? SplitBmm::apply(a3, b3) : bmm_split(a3, b3);
  auto shape = a.sizes().vec();
  shape.back() = n;
  return out.view(shape);
}

bool set_cpu_kernels(bool enabled) { return g_enabled.exchange(enabled); }

}  // namespace sa
