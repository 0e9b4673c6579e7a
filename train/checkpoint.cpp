#include "train/checkpoint.h"

#include <fmt/format.h>
#include <torch/torch.h>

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
  write_checkpoint_meta(archive, meta);
  std::ostringstream rng;
  rng << project_rng();
  archive.write("project_rng", c10::IValue(rng.str()));
  archive.write("torch_rng", at::detail::getDefaultCPUGenerator().get_state());
  write_atomic_with(path, [&](const std::string& tmp) { archive.save_to(tmp); });
}

void restore_checkpoint(torch::serialize::InputArchive& archive, const std::string& path,
                        Denoiser& model, torch::optim::AdamW* optimizer, Denoiser* ema) {
  load_checkpoint_weights(archive, "model", model, path);
  try {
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
}

CheckpointMeta load_checkpoint(const std::string& path, Denoiser& model,
                               torch::optim::AdamW* optimizer, Denoiser* ema) {
  auto archive = open_checkpoint(path);
  CheckpointMeta meta = read_checkpoint_meta(archive, path);
  restore_checkpoint(archive, path, model, optimizer, ema);
  return meta;
}

}  // namespace sa
