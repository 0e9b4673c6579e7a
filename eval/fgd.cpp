#include "eval/fgd.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <filesystem>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "core/progress.h"
#include "data/dataset/clip_store.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"

namespace sa::eval {
namespace {

// A strided temporal convolution: x [B, K, C] -> [B, K', out] (no padding).
struct StridedConvImpl : torch::nn::Module {
  int kernel, stride;
  torch::nn::Linear linear{nullptr};
  StridedConvImpl(int in, int out, int kernel_, int stride_) : kernel(kernel_), stride(stride_) {
    linear = register_module("linear", torch::nn::Linear(in * kernel, out));
  }
  torch::Tensor forward(const torch::Tensor& x) {
    auto w = x.unfold(1, kernel, stride);  // [B, K', C, k]
    return linear->forward(w.transpose(2, 3).reshape({x.size(0), w.size(1), -1}));
  }
};
TORCH_MODULE(StridedConv);

int conv_out(int k) { return (k - 4) / 2 + 1; }

constexpr double kStdFloor = 0.05;

struct AutoencoderImpl : torch::nn::Module {
  StridedConv c1{nullptr}, c2{nullptr};
  torch::nn::Linear to_latent{nullptr}, d1{nullptr}, d2{nullptr};
  int window, dim;
  AutoencoderImpl(int window_, int dim_, int latent) : window(window_), dim(dim_) {
    const int h = 128, k2 = conv_out(conv_out(window));
    c1 = register_module("c1", StridedConv(dim, h, 4, 2));
    c2 = register_module("c2", StridedConv(h, h, 4, 2));
    to_latent = register_module("to_latent", torch::nn::Linear(h * k2, latent));
    d1 = register_module("d1", torch::nn::Linear(latent, 256));
    d2 = register_module("d2", torch::nn::Linear(256, window * dim));
  }
  torch::Tensor encode(const torch::Tensor& x) {  // [B, W, D] -> [B, latent]
    auto h = torch::silu(c2->forward(torch::silu(c1->forward(x))));
    return to_latent->forward(h.flatten(1));
  }
  torch::Tensor decode(const torch::Tensor& z) {
    return d2->forward(torch::silu(d1->forward(z))).view({-1, window, dim});
  }
};
TORCH_MODULE(Autoencoder);

torch::Tensor stack_windows(const std::vector<FeatureMatrix>& w) {
  std::vector<torch::Tensor> t;
  for (const auto& m : w)
    t.push_back(
        torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32)
            .clone());
  return torch::stack(t);
}

}  // namespace

std::string fgd_extractor_path(const Config& config) {
  return config.eval.fgd_extractor.empty() ? run_dir(config) + "/fgd_extractor.pt"
                                           : config.eval.fgd_extractor;
}

std::vector<FeatureMatrix> motion_windows(const Motion& motion, int window, int hop,
                                          const Eigen::Vector3d& forward_local) {
  std::vector<FeatureMatrix> out;
  for (int s = 0; s + window <= motion.frames; s += hop) {
    Motion w = slice_motion(motion, s, window);
    canonicalize(w, 0, forward_local);
    out.push_back(motion_to_features(w));
  }
  return out;
}

struct FgdExtractor::Impl {
  FgdInfo info;
  Autoencoder model{nullptr};
  torch::Tensor mean, std;
};

FgdExtractor::FgdExtractor(const std::string& path) : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(
        fmt::format("{}: no FGD extractor; run 'socialagent train-fgd --config ...' first", path));
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(path);
    auto get = [&](const char* key) {
      at::Tensor t;
      ar.read(key, t);
      return t;
    };
    FgdInfo& i = impl_->info;
    i.window = static_cast<int>(get("window").item<int64_t>());
    i.hop = static_cast<int>(get("hop").item<int64_t>());
    i.latent = static_cast<int>(get("latent").item<int64_t>());
    i.motion_dim = static_cast<int>(get("motion_dim").item<int64_t>());
    i.reconstruction_mse = get("reconstruction_mse").item<double>();
    i.baseline_mse = get("baseline_mse").item<double>();
    i.steps = get("steps").item<int64_t>();
    i.windows = get("windows").item<int64_t>();
    impl_->mean = get("mean");
    impl_->std = get("std");
    impl_->model = Autoencoder(i.window, i.motion_dim, i.latent);
    torch::serialize::InputArchive m;
    ar.read("model", m);
    impl_->model->load(m);
  } catch (const c10::Error& e) {
    throw InputError(fmt::format("{}: not an FGD extractor ({})", path,
                                 std::string(e.what_without_backtrace()).substr(0, 120)));
  }
  impl_->model->eval();
}

FgdExtractor::FgdExtractor(const FgdInfo& info) : impl_(std::make_unique<Impl>()) {
  impl_->info = info;
  impl_->model = Autoencoder(info.window, info.motion_dim, info.latent);
  impl_->model->eval();
  impl_->mean = torch::zeros({info.window, info.motion_dim});
  impl_->std = torch::ones({info.window, info.motion_dim});
}

FgdExtractor::~FgdExtractor() = default;
FgdExtractor::FgdExtractor(FgdExtractor&&) noexcept = default;
const FgdInfo& FgdExtractor::info() const { return impl_->info; }

Eigen::MatrixXd FgdExtractor::encode(const Motion& motion, const Eigen::Vector3d& forward) const {
  const FgdInfo& i = impl_->info;
  if (feature_dim(motion.skeleton) != i.motion_dim)
    throw InputError(fmt::format(
        "FGD extractor: trained on {}-dimensional features, the motion has {} joints ({})",
        i.motion_dim, motion.joints(), feature_dim(motion.skeleton)));
  auto windows = motion_windows(motion, i.window, i.hop, forward);
  Eigen::MatrixXd out(windows.size(), i.latent);
  if (windows.empty()) return out;
  torch::NoGradGuard ng;
  auto z = impl_->model->encode((stack_windows(windows) - impl_->mean) / impl_->std)
               .to(torch::kFloat64)
               .contiguous();
  out = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      z.data_ptr<double>(), z.size(0), z.size(1));
  return out;
}

FgdInfo train_fgd_extractor(const Config& config) {
  const EvalConfig& ec = config.eval;
  ClipStore store(config.data.store);
  const StoreMeta& meta = store.meta();
  Skeleton skeleton = store_skeleton(meta);
  Eigen::Vector3d forward =
      skeleton_forward(skeleton, find_mirror_pairs(skeleton, config.data.mirror_pairs));
  std::vector<FeatureMatrix> train, held;
  const int D = meta.motion_dim, K = meta.clip_frames;
  for (int64_t c = 0; c < store.size(); ++c) {
    const std::string& split = store.splits()[c];
    if (split == "test") continue;
    std::vector<float> rows = store.read_rows("motion", c, 1);
    FeatureMatrix f = Eigen::Map<FeatureMatrix>(rows.data(), K, D);
    Motion m = features_to_motion(f, skeleton, meta.fps);
    auto w = motion_windows(m, ec.fgd_window, ec.fgd_hop, forward);
    auto& dst = split == "val" ? held : train;
    dst.insert(dst.end(), w.begin(), w.end());
  }
  if (train.empty())
    throw InputError(fmt::format("{}: no train clips of {} frames for the FGD extractor",
                                 config.data.store, ec.fgd_window));
  if (held.empty()) {  // no val split: hold out every tenth window
    std::vector<FeatureMatrix> keep;
    for (size_t i = 0; i < train.size(); ++i) (i % 10 == 9 ? held : keep).push_back(train[i]);
    train.swap(keep);
    if (held.empty()) held = train;
  }
  torch::manual_seed(static_cast<uint64_t>(config.runtime.seed));
  auto x = stack_windows(train), v = stack_windows(held);
  // A floor on the std (feature units: radians, metres): near-constant dimensions of a
  // regular dataset must not blow small deviations up by orders of magnitude.
  auto mean = x.mean({0}), std = x.std(0).clamp_min(kStdFloor);
  x = (x - mean) / std, v = (v - mean) / std;
  Autoencoder model(ec.fgd_window, D, ec.fgd_latent);
  torch::optim::AdamW opt(model->parameters(),
                          torch::optim::AdamWOptions(ec.fgd_lr).weight_decay(0));
  Progress progress("train-fgd", ec.fgd_steps, "steps");
  const int64_t N = x.size(0);
  for (int64_t step = 0; step < ec.fgd_steps; ++step) {
    auto idx = torch::randint(N, {std::min<int64_t>(ec.fgd_batch, N)}, torch::kLong);
    auto batch = x.index_select(0, idx);
    auto loss = torch::mse_loss(model->decode(model->encode(batch)), batch);
    opt.zero_grad();
    loss.backward();
    opt.step();
    if (step % 50 == 0 || step + 1 == ec.fgd_steps)
      progress.advance(step + 1 - progress.done(), fmt::format("loss {:.4f}", loss.item<double>()));
  }
  FgdInfo info;
  info.window = ec.fgd_window, info.hop = ec.fgd_hop, info.latent = ec.fgd_latent,
  info.motion_dim = D;
  info.steps = ec.fgd_steps, info.windows = N;
  {
    torch::NoGradGuard ng;
    model->eval();
    info.reconstruction_mse = torch::mse_loss(model->decode(model->encode(v)), v).item<double>();
    info.baseline_mse = v.pow(2).mean().item<double>();
  }
  const std::string path = fgd_extractor_path(config);
  torch::serialize::OutputArchive ar, m;
  model->save(m);
  ar.write("model", m);
  ar.write("window", torch::tensor(int64_t{info.window}));
  ar.write("hop", torch::tensor(int64_t{info.hop}));
  ar.write("latent", torch::tensor(int64_t{info.latent}));
  ar.write("motion_dim", torch::tensor(int64_t{D}));
  ar.write("reconstruction_mse", torch::tensor(info.reconstruction_mse, torch::kFloat64));
  ar.write("baseline_mse", torch::tensor(info.baseline_mse, torch::kFloat64));
  ar.write("steps", torch::tensor(info.steps));
  ar.write("windows", torch::tensor(info.windows));
  ar.write("mean", mean);
  ar.write("std", std);
  write_atomic_with(path, [&](const std::string& tmp) { ar.save_to(tmp); });
  log::info(
      "FGD extractor: {} windows of {} frames, held-out reconstruction MSE {:.4f} (mean-window "
      "baseline {:.4f}) -> {}",
      N, info.window, info.reconstruction_mse, info.baseline_mse, path);
  return info;
}

}  // namespace sa::eval
