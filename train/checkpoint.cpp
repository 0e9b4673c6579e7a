#include "train/checkpoint.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/runtime.h"

namespace sa {

void save_checkpoint(const std::string& path, const CheckpointMeta& meta, Denoiser& model,
                     torch::optim::AdamW& optimizer, Denoiser* ema) {
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive model_ar, opt_ar;
  model->save(model_ar);
  archive.write("model", model_ar);
  optimizer.save(opt_ar);
  archive.write("optimizer", opt_ar);
  if (ema) {
    torch::serialize::OutputArchive ema_ar;
    (*ema)->save(ema_ar);
    archive.write("ema", ema_ar);
  }
  archive.write("step", torch::tensor(meta.step, torch::kLong));
  archive.write("motion_dim", torch::tensor(int64_t{meta.motion_dim}));
  archive.write("audio_dim", torch::tensor(int64_t{meta.audio_dim}));
  archive.write("config_yaml", c10::IValue(meta.config_yaml));
  archive.write("audio_features", c10::IValue(meta.audio_features));
  std::ostringstream rng;
  rng << project_rng();
  archive.write("project_rng", c10::IValue(rng.str()));
  archive.write("torch_rng", at::detail::getDefaultCPUGenerator().get_state());
  write_atomic_with(path, [&](const std::string& tmp) { archive.save_to(tmp); });
}

namespace {

torch::serialize::InputArchive open(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(fmt::format("{}: no such checkpoint", path));
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw InputError(fmt::format("{}: not a readable checkpoint", path));
  }
  return archive;
}

CheckpointMeta read_meta(torch::serialize::InputArchive& archive, const std::string& path) {
  CheckpointMeta meta;
  try {
    at::Tensor t;
    archive.read("step", t);
    meta.step = t.item<int64_t>();
    archive.read("motion_dim", t);
    meta.motion_dim = static_cast<int>(t.item<int64_t>());
    archive.read("audio_dim", t);
    meta.audio_dim = static_cast<int>(t.item<int64_t>());
    c10::IValue v;
    archive.read("config_yaml", v);
    meta.config_yaml = v.toStringRef();
    archive.read("audio_features", v);
    meta.audio_features = v.toStringRef();
  } catch (const c10::Error&) {
    throw InputError(fmt::format("{}: not a socialagent training checkpoint", path));
  }
  return meta;
}

}  // namespace

CheckpointMeta read_checkpoint_meta(const std::string& path) {
  auto archive = open(path);
  return read_meta(archive, path);
}

CheckpointMeta load_checkpoint(const std::string& path, Denoiser& model,
                               torch::optim::AdamW* optimizer, Denoiser* ema) {
  auto archive = open(path);
  CheckpointMeta meta = read_meta(archive, path);
  try {
    torch::serialize::InputArchive model_ar;
    archive.read("model", model_ar);
    model->load(model_ar);
    if (optimizer) {
      torch::serialize::InputArchive opt_ar;
      archive.read("optimizer", opt_ar);
      optimizer->load(opt_ar);
    }
    if (ema) {
      torch::serialize::InputArchive ema_ar;
      if (archive.try_read("ema", ema_ar)) (*ema)->load(ema_ar);
    }
    c10::IValue rng;
    if (archive.try_read("project_rng", rng)) {
      std::istringstream in(rng.toStringRef());
      in >> project_rng();
    }
    at::Tensor state;
    if (archive.try_read("torch_rng", state)) {
      at::Generator gen = at::detail::getDefaultCPUGenerator();
      gen.set_state(state);
    }
  } catch (const c10::Error& e) {
    throw InputError(fmt::format("{}: does not fit this model ({})", path,
                                 std::string(e.what_without_backtrace()).substr(0, 120)));
  }
  return meta;
}

}  // namespace sa
