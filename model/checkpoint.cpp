#include "model/checkpoint.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "data/motion/features.h"

namespace sa {
namespace {

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

}  // namespace

void write_checkpoint_meta(torch::serialize::OutputArchive& archive, const CheckpointMeta& meta) {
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
}

torch::serialize::InputArchive open_checkpoint(const std::string& path) {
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

CheckpointMeta read_checkpoint_meta(torch::serialize::InputArchive& archive,
                                    const std::string& path) {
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

CheckpointMeta read_checkpoint_meta(const std::string& path) {
  auto archive = open_checkpoint(path);
  return read_checkpoint_meta(archive, path);
}

void load_checkpoint_weights(torch::serialize::InputArchive& archive, const char* key,
                             Denoiser& model, const std::string& path) {
  try {
    torch::serialize::InputArchive ar;
    archive.read(key, ar);
    model->load(ar);
  } catch (const c10::Error& e) {
    throw InputError(fmt::format("{}: does not fit this model ({})", path,
                                 std::string(e.what_without_backtrace()).substr(0, 120)));
  }
}

TrainedModel load_trained_model(const std::string& path, bool prefer_ema) {
  auto archive = open_checkpoint(path);
  TrainedModel t;
  t.meta = read_checkpoint_meta(archive, path);
  t.config = parse_config_text(t.meta.config_yaml, path + " (config)");
  t.model = Denoiser(DenoiserOptions{t.meta.motion_dim, t.meta.audio_dim, t.config.model});
  torch::serialize::InputArchive probe;
  t.ema = prefer_ema && archive.try_read("ema", probe);
  load_checkpoint_weights(archive, t.ema ? "ema" : "model", t.model, path);
  t.model->eval();
  return t;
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
