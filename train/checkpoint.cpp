#include "train/checkpoint.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/runtime.h"
#include "data/motion/features.h"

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
  std::string names;
  for (const auto& n : meta.store.joint_names) names += n + "\n";
  archive.write("joint_names", c10::IValue(names));
  archive.write("parents", torch::tensor(std::vector<int64_t>(meta.store.parents.begin(),
                                                              meta.store.parents.end())));
  archive.write("offsets", torch::tensor(meta.store.offsets, torch::kFloat64));
  archive.write("translated", torch::tensor(std::vector<int64_t>(meta.store.translated.begin(),
                                                                 meta.store.translated.end()),
                                            torch::kLong));
  archive.write("source_skeleton", c10::IValue(source_skeleton_json(meta.store)));
  archive.write("fps", torch::tensor(int64_t{meta.store.fps}));
  archive.write("clip_frames", torch::tensor(int64_t{meta.store.clip_frames}));
  archive.write("motion_mean", torch::tensor(meta.motion_mean));
  archive.write("motion_std", torch::tensor(meta.motion_std));
  std::ostringstream rng;
  rng << project_rng();
  archive.write("project_rng", c10::IValue(rng.str()));
  archive.write("torch_rng", at::detail::getDefaultCPUGenerator().get_state());
  write_atomic_with(path, [&](const std::string& tmp) { archive.save_to(tmp); });
}

namespace {

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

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
    // A fresh tensor per key: reading into a defined tensor keeps its dtype.
    auto tensor = [&](const char* key) {
      at::Tensor t;
      archive.read(key, t);
      return t;
    };
    at::Tensor t = tensor("step");
    meta.step = t.item<int64_t>();
    t = tensor("motion_dim");
    meta.motion_dim = static_cast<int>(t.item<int64_t>());
    t = tensor("audio_dim");
    meta.audio_dim = static_cast<int>(t.item<int64_t>());
    c10::IValue v;
    archive.read("config_yaml", v);
    meta.config_yaml = v.toStringRef();
    archive.read("audio_features", v);
    meta.audio_features = v.toStringRef();
    archive.read("joint_names", v);
    std::istringstream names(v.toStringRef());
    for (std::string n; std::getline(names, n);) meta.store.joint_names.push_back(n);
    t = tensor("parents");
    for (int64_t i = 0; i < t.numel(); ++i)
      meta.store.parents.push_back(static_cast<int32_t>(t[i].item<int64_t>()));
    t = tensor("offsets");
    meta.store.offsets.assign(t.data_ptr<double>(), t.data_ptr<double>() + t.numel());
    at::Tensor tr;  // checkpoints from before translated joints have neither key
    if (archive.try_read("translated", tr)) {
      for (int64_t i = 0; i < tr.numel(); ++i)
        meta.store.translated.push_back(static_cast<int32_t>(tr[i].item<int64_t>()));
    }
    if (archive.try_read("source_skeleton", v))
      read_source_skeleton_json(meta.store, v.toStringRef(), path);
    t = tensor("fps");
    meta.store.fps = static_cast<int>(t.item<int64_t>());
    t = tensor("clip_frames");
    meta.store.clip_frames = static_cast<int>(t.item<int64_t>());
    meta.store.motion_dim = meta.motion_dim;
    meta.store.audio_dim = meta.audio_dim;
    meta.store.audio_features = meta.audio_features;
    t = tensor("motion_mean");
    meta.motion_mean.assign(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
    t = tensor("motion_std");
    meta.motion_std.assign(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  } catch (const c10::Error& e) {
    throw InputError(fmt::format("{}: not a socialagent training checkpoint ({})", path,
                                 first_line(e.what_without_backtrace())));
  }
  const StoreMeta& st = meta.store;
  const size_t J = st.joint_names.size();
  const int D = feature_dim(static_cast<int>(J), static_cast<int>(st.translated.size()));
  std::string bad = skeleton_meta_problem(st);
  if (bad.empty() && meta.motion_dim != D)
    bad = fmt::format("motion_dim {} where {} joints ({} translated) give {}", meta.motion_dim, J,
                      st.translated.size(), D);
  if (bad.empty() && (meta.motion_mean.size() != size_t(D) || meta.motion_std.size() != size_t(D)))
    bad = fmt::format("normalisation of {} and {} values for {} features", meta.motion_mean.size(),
                      meta.motion_std.size(), D);
  if (bad.empty() && meta.audio_dim <= 0) bad = fmt::format("audio_dim {}", meta.audio_dim);
  if (!bad.empty()) throw InputError(fmt::format("{}: inconsistent checkpoint: {}", path, bad));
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

bool load_sampling_weights(const std::string& path, Denoiser& model, bool prefer_ema) {
  auto archive = open(path);
  try {
    torch::serialize::InputArchive ar;
    if (prefer_ema && archive.try_read("ema", ar)) {
      model->load(ar);
      return true;
    }
    archive.read("model", ar);
    model->load(ar);
  } catch (const c10::Error& e) {
    throw InputError(fmt::format("{}: does not fit this model ({})", path,
                                 std::string(e.what_without_backtrace()).substr(0, 120)));
  }
  return false;
}

void check_checkpoint_fits_store(const CheckpointMeta& meta, const std::string& checkpoint,
                                 const StoreMeta& store, const std::string& store_path) {
  const StoreMeta& c = meta.store;
  auto names = [](const StoreMeta& m) {
    std::string s;
    for (size_t j = 0; j < m.joint_names.size() && j < 4; ++j)
      s += (j ? ", " : "") + m.joint_names[j];
    return fmt::format("{} joints: {}{}", m.joint_names.size(), s,
                       m.joint_names.size() > 4 ? ", ..." : "");
  };
  std::string what;
  if (c.joint_names != store.joint_names)
    what = fmt::format("another skeleton ({} against {})", names(c), names(store));
  else if (c.translated != store.translated)
    what = fmt::format("other translated joints ({} against {})", c.translated.size(),
                       store.translated.size());
  else if (meta.motion_dim != store.motion_dim)
    what = fmt::format("{} motion features against {}", meta.motion_dim, store.motion_dim);
  else if (meta.audio_dim != store.audio_dim || meta.audio_features != store.audio_features)
    what = fmt::format("audio '{}' ({}) against '{}' ({})", meta.audio_features, meta.audio_dim,
                       store.audio_features, store.audio_dim);
  else if (c.fps != store.fps)
    what = fmt::format("{} fps against {}", c.fps, store.fps);
  if (!what.empty())
    throw InputError(
        fmt::format("{}: trained on {} than the store {}", checkpoint, what, store_path));
}

}  // namespace sa
