#include "data/dataset/clip_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <tuple>

#include "core/errors.h"
#include "data/dataset/hdf5_file.h"
#include "data/motion/features.h"

namespace sa {

std::string skeleton_meta_problem(const StoreMeta& m) {
  const size_t J = m.joint_names.size();
  if (J == 0) return "joint_names: empty";
  if (m.parents.size() != J)
    return fmt::format("parents: {} entries for {} joints", m.parents.size(), J);
  for (size_t j = 0; j < J; ++j) {
    const int p = m.parents[j];
    if (j == 0 ? p != -1 : (p < 0 || p >= static_cast<int>(j)))
      return fmt::format("parents[{}] = {}: not a joint before it", j, p);
  }
  if (m.offsets.size() != 3 * J)
    return fmt::format("offsets: {} values for {} joints", m.offsets.size(), J);
  for (int32_t k : m.translated)
    if (k < 1 || size_t(k) >= J) return fmt::format("translated joint {} of {}", k, J);
  if (m.fps <= 0 || m.clip_frames <= 0)
    return fmt::format("fps {} and clip_frames {} must be positive", m.fps, m.clip_frames);
  return "";
}

Skeleton store_skeleton(const StoreMeta& m) {
  Skeleton s;
  s.names = m.joint_names;
  s.parents.assign(m.parents.begin(), m.parents.end());
  for (size_t j = 0; j < m.joint_names.size(); ++j) {
    s.offsets.emplace_back(m.offsets[3 * j], m.offsets[3 * j + 1], m.offsets[3 * j + 2]);
    s.end_sites.emplace_back();
  }
  for (int32_t k : m.translated) {
    if (k < 1 || k >= s.size())
      throw InputError(
          fmt::format("translated joint {} outside the skeleton's {} joints", k, s.size()));
    s.translated.push_back(k);
  }
  return s;
}

void set_rig(StoreMeta& meta, const FeatureRig& rig) {
  const Skeleton& s = rig.skeleton;
  meta.joint_names = s.names;
  meta.parents.assign(s.parents.begin(), s.parents.end());
  meta.offsets.clear();
  for (const auto& o : s.offsets) meta.offsets.insert(meta.offsets.end(), {o.x(), o.y(), o.z()});
  meta.translated.assign(s.translated.begin(), s.translated.end());
  meta.motion_dim = feature_dim(s);
  bool plain = !rig.folds() && s.translated.empty();
  for (int j = 1; j < rig.source.size(); ++j) plain = plain && !rig.source.has_position_channels(j);
  meta.root_joint = rig.source.names.empty() ? "" : rig.source.names[rig.root];
  meta.source = plain ? Skeleton{} : rig.source;
  meta.source.translated.clear();
}

FeatureRig store_rig(const StoreMeta& meta) {
  Skeleton features = store_skeleton(meta);
  if (meta.source.names.empty()) {
    FeatureRig rig;
    rig.source = features;
    rig.source.translated.clear();
    for (int j = 0; j < features.size(); ++j) rig.joints.push_back(j);
    rig.skeleton = features;
    return rig;
  }
  std::vector<int> translated;  // in the source's indexing
  for (int k : features.translated) {
    const int j = meta.source.find(features.names.at(k));
    if (j < 0)
      throw InputError("store: translated joint '" + features.names[k] + "' not in the source");
    translated.push_back(j);
  }
  FeatureRig rig = rig_with_root(meta.source, meta.source.find(meta.root_joint), translated);
  if (rig.skeleton.names != features.names)
    throw InputError("store: source_skeleton does not match joint_names");
  // The store's offsets below the root (a jittering translation's mean stands in for it).
  for (int i = 1; i < rig.skeleton.size(); ++i) rig.skeleton.offsets[i] = features.offsets[i];
  return rig;
}

std::string source_skeleton_json(const StoreMeta& meta) {
  if (meta.source.names.empty()) return "";
  nlohmann::json j;
  j["root_joint"] = meta.root_joint;
  j["rotation_order"] = meta.rotation_order;
  j["names"] = meta.source.names;
  j["parents"] = meta.source.parents;
  std::vector<double> offsets;
  for (const auto& o : meta.source.offsets) offsets.insert(offsets.end(), {o.x(), o.y(), o.z()});
  j["offsets"] = offsets;
  std::vector<int> channels;
  for (int k = 0; k < meta.source.size(); ++k)
    channels.push_back(meta.source.has_position_channels(k));
  j["position_channels"] = channels;
  return j.dump();
}

void read_source_skeleton_json(StoreMeta& meta, const std::string& text, const std::string& where) {
  meta.source = Skeleton{};
  if (text.empty()) return;
  try {
    auto j = nlohmann::json::parse(text);
    meta.root_joint = j.at("root_joint").get<std::string>();
    meta.rotation_order = j.value("rotation_order", std::string("ZXY"));
    try {
      parse_euler_order(meta.rotation_order);
    } catch (const std::invalid_argument&) {
      throw InputError(where + ": source_skeleton: rotation_order '" + meta.rotation_order +
                       "' is not an order of X, Y, Z");
    }
    Skeleton& s = meta.source;
    s.names = j.at("names").get<std::vector<std::string>>();
    s.parents = j.at("parents").get<std::vector<int>>();
    auto offsets = j.at("offsets").get<std::vector<double>>();
    auto channels = j.at("position_channels").get<std::vector<int>>();
    const size_t J = s.names.size();
    if (s.parents.size() != J || offsets.size() != 3 * J || channels.size() != J)
      throw InputError(where + ": source_skeleton: its arrays differ in length");
    for (size_t k = 0; k < J; ++k) {
      if (s.parents[k] >= static_cast<int>(k) || s.parents[k] < (k == 0 ? -1 : 0))
        throw InputError(
            fmt::format("{}: source_skeleton: joint {} has parent {}", where, k, s.parents[k]));
      s.offsets.emplace_back(offsets[3 * k], offsets[3 * k + 1], offsets[3 * k + 2]);
      s.end_sites.emplace_back();
      s.position_channels.push_back(channels[k] != 0);
    }
    if (s.find(meta.root_joint) < 0)
      throw InputError(where + ": source_skeleton: root_joint '" + meta.root_joint +
                       "' is not one of its joints");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": source_skeleton: " + e.what());
  }
}

struct ClipStoreWriter::Impl {
  Impl(const std::string& path, const StoreMeta& m)
      : meta(m),
        file(path, 'w'),
        motion(file, "motion", h5::Type::kFloat32, {hsize_t(m.clip_frames), hsize_t(m.motion_dim)},
               16),
        audio_self(file, "audio_self", h5::Type::kFloat32,
                   {hsize_t(m.clip_frames), hsize_t(m.audio_dim)}, 16),
        audio_partner(file, "audio_partner", h5::Type::kFloat32,
                      {hsize_t(m.clip_frames), hsize_t(m.audio_dim)}, 16),
        state(file, "state", h5::Type::kUint8, {hsize_t(m.clip_frames)}),
        session(file, "session", h5::Type::kString, {}, 256),
        person(file, "person", h5::Type::kInt32, {}, 256),
        mirrored(file, "mirrored", h5::Type::kUint8, {}, 256),
        start_frame(file, "start_frame", h5::Type::kInt32, {}, 256),
        split(file, "split", h5::Type::kString, {}, 256),
        partner_xz(file, "partner_xz", h5::Type::kFloat32, {2}, 256),
        sum(m.motion_dim, 0.0),
        sum_sq(m.motion_dim, 0.0) {}

  StoreMeta meta;
  h5::File file;
  h5::AppendableDataset motion, audio_self, audio_partner, state, session, person, mirrored,
      start_frame, split, partner_xz;
  std::vector<double> sum, sum_sq;
  int64_t stat_rows = 0;
};

ClipStoreWriter::ClipStoreWriter(const std::string& path, const StoreMeta& meta)
    : impl_(std::make_unique<Impl>(path, meta)) {}

ClipStoreWriter::~ClipStoreWriter() = default;

void ClipStoreWriter::append(const ClipBatch& b) {
  if (b.count == 0) return;
  Impl& s = *impl_;
  const hsize_t n = b.count;
  auto strings = [](const std::vector<std::string>& v) {
    std::vector<const char*> p;
    for (const auto& x : v) p.push_back(x.c_str());
    return p;
  };
  s.motion.append(b.motion.data(), n);
  s.audio_self.append(b.audio_self.data(), n);
  s.audio_partner.append(b.audio_partner.data(), n);
  s.state.append(b.state.data(), n);
  s.session.append(strings(b.session).data(), n);
  s.person.append(b.person.data(), n);
  s.mirrored.append(b.mirrored.data(), n);
  s.start_frame.append(b.start_frame.data(), n);
  s.split.append(strings(b.split).data(), n);
  std::vector<float> xz = b.partner_xz;
  xz.resize(2 * n, std::nanf(""));  // a batch without it: no partner
  s.partner_xz.append(xz.data(), n);
  const int K = s.meta.clip_frames, D = s.meta.motion_dim;
  for (int c = 0; c < b.count; ++c) {
    if (b.split[c] != "train") continue;
    const float* rows = b.motion.data() + static_cast<size_t>(c) * K * D;
    for (int k = 0; k < K; ++k) {
      for (int d = 0; d < D; ++d) {
        double v = rows[k * D + d];
        s.sum[d] += v;
        s.sum_sq[d] += v * v;
      }
    }
    s.stat_rows += K;
  }
}

int64_t ClipStoreWriter::finish() {
  Impl& s = *impl_;
  const int D = s.meta.motion_dim;
  std::vector<float> mean(D, 0.0f), stdev(D, 1.0f);
  if (s.stat_rows > 0) {
    for (int d = 0; d < D; ++d) {
      double m = s.sum[d] / s.stat_rows;
      double var = std::max(0.0, s.sum_sq[d] / s.stat_rows - m * m);
      mean[d] = static_cast<float>(m);
      // A floor keeps constant features (e.g. the canonical start) from dividing by ~0.
      stdev[d] = static_cast<float>(std::max(std::sqrt(var), 1e-4));
    }
  }
  s.file.create_group("stats");
  s.file.write("stats/motion_mean", mean, {hsize_t(D)});
  s.file.write("stats/motion_std", stdev, {hsize_t(D)});
  s.file.write_attr("fps", int64_t{s.meta.fps});
  s.file.write_attr("clip_frames", int64_t{s.meta.clip_frames});
  s.file.write_attr("audio_features", s.meta.audio_features);
  s.file.write_attr("audio_dim", int64_t{s.meta.audio_dim});
  s.file.write_attr("joint_names", s.meta.joint_names);
  s.file.write_attr("parents", s.meta.parents);
  s.file.write_attr("offsets", s.meta.offsets, {s.meta.joint_names.size(), 3});
  std::string layout =
      "per frame: J x 3 exponential maps (joint_names order, root first), root position (3, m), "
      "root displacement since the previous frame (3, m)";
  if (!s.meta.translated.empty()) {
    std::vector<std::string> names;
    layout += ", then the local translation (3, m) of each of";
    for (int k : s.meta.translated) {
      names.push_back(s.meta.joint_names.at(k));
      layout += " " + names.back();
    }
    s.file.write_attr("translated_joints", names);
  }
  layout += "; Y up; each clip starts at x=z=0 facing +X";
  s.file.write_attr("feature_layout", layout);
  if (!s.meta.source.names.empty()) {
    s.file.write_attr("root_joint", s.meta.root_joint);
    s.file.write_attr("source_skeleton", source_skeleton_json(s.meta));
  }
  s.file.write_attr("stats_rows", s.stat_rows);
  return static_cast<int64_t>(s.motion.rows());
}

struct ClipStore::Impl {
  explicit Impl(const std::string& path) : file(path, 'r') {
    meta.fps = static_cast<int>(file.read_attr_int("fps"));
    meta.clip_frames = static_cast<int>(file.read_attr_int("clip_frames"));
    meta.audio_features = file.read_attr_string("audio_features");
    meta.joint_names = file.read_attr_strings("joint_names");
    meta.parents = file.read_attr_ints("parents");
    meta.offsets = file.read_attr_doubles("offsets");
    if (file.has_attr("translated_joints")) {
      for (const auto& name : file.read_attr_strings("translated_joints")) {
        auto it = std::find(meta.joint_names.begin(), meta.joint_names.end(), name);
        if (it == meta.joint_names.end())
          file.fail("translated_joints: '" + name + "' is not in joint_names");
        meta.translated.push_back(static_cast<int32_t>(it - meta.joint_names.begin()));
      }
    }
    if (file.has_attr("source_skeleton"))
      read_source_skeleton_json(meta, file.read_attr_string("source_skeleton"), path);
    check_shapes();
    splits = file.read_strings("split");
    sessions = file.read_strings("session");
  }

  // What the file declares against what it holds, before anything reads a row.
  void check_shapes() {
    const size_t J = meta.joint_names.size();
    if (std::string problem = skeleton_meta_problem(meta); !problem.empty()) file.fail(problem);
    const int64_t declared_audio = file.read_attr_int("audio_dim");
    const int D = feature_dim(static_cast<int>(J), static_cast<int>(meta.translated.size()));
    auto md = file.dims("motion"), ad = file.dims("audio_self"), pd = file.dims("audio_partner");
    for (const char* name : {"motion", "audio_self", "audio_partner"}) {
      if (file.element_class(name) != "float")
        file.fail(
            fmt::format("{}: {} values where floats are expected", name, file.element_class(name)));
    }
    auto shape = [](const std::vector<hsize_t>& d) {
      std::string s;
      for (hsize_t x : d) s += (s.empty() ? "" : ", ") + std::to_string(x);
      return "[" + s + "]";
    };
    if (md.size() != 3 || md[1] != hsize_t(meta.clip_frames) || md[2] != hsize_t(D))
      file.fail(fmt::format(
          "motion is {}, but the attributes declare [N, {}, {}] ({} joints{})", shape(md),
          meta.clip_frames, D, J,
          meta.translated.empty() ? "" : fmt::format(", {} translated", meta.translated.size())));
    for (const auto& [name, d] :
         {std::pair<const char*, const std::vector<hsize_t>&>{"audio_self", ad},
          {"audio_partner", pd}}) {
      if (d.size() != 3 || d[0] != md[0] || d[1] != md[1] || int64_t(d[2]) != declared_audio)
        file.fail(fmt::format("{} is {}, but motion is {} and audio_dim is {}", name, shape(d),
                              shape(md), declared_audio));
    }
    for (const char* name : {"stats/motion_mean", "stats/motion_std"}) {
      auto sd = file.dims(name);
      if (sd.size() != 1 || sd[0] != hsize_t(D))
        file.fail(fmt::format("{} is {}, but motion has {} features", name, shape(sd), D));
    }
    for (const char* name : {"split", "session", "state"}) {
      auto d = file.dims(name);
      if (d.empty() || d[0] != md[0])
        file.fail(fmt::format("{} is {}, but the store holds {} clips", name, shape(d), md[0]));
    }
    count = static_cast<int64_t>(md[0]);
    meta.motion_dim = D;
    meta.audio_dim = static_cast<int>(declared_audio);
  }
  h5::File file;
  StoreMeta meta;
  int64_t count = 0;
  std::vector<std::string> splits, sessions;
};

ClipStore::ClipStore(const std::string& path) : impl_(std::make_unique<Impl>(path)) {}
ClipStore::~ClipStore() = default;
const StoreMeta& ClipStore::meta() const { return impl_->meta; }
int64_t ClipStore::size() const { return impl_->count; }
const std::vector<std::string>& ClipStore::splits() const { return impl_->splits; }
const std::vector<std::string>& ClipStore::sessions() const { return impl_->sessions; }
std::vector<float> ClipStore::motion_mean() const {
  return impl_->file.read_floats("stats/motion_mean");
}
std::vector<float> ClipStore::motion_std() const {
  return impl_->file.read_floats("stats/motion_std");
}
std::vector<float> ClipStore::read_rows(const std::string& dataset, int64_t start,
                                        int64_t count) const {
  return impl_->file.read_float_rows(dataset, static_cast<hsize_t>(start),
                                     static_cast<hsize_t>(count));
}
std::vector<uint8_t> ClipStore::states() const { return impl_->file.read_bytes("state"); }
std::vector<float> ClipStore::partner_xz() const {
  if (!impl_->file.exists("partner_xz"))
    return std::vector<float>(2 * static_cast<size_t>(impl_->count), std::nanf(""));
  std::vector<float> v = impl_->file.read_floats("partner_xz");
  if (v.size() != 2 * static_cast<size_t>(impl_->count))
    impl_->file.fail(fmt::format("partner_xz holds {} values, but the store holds {} clips",
                                 v.size(), impl_->count));
  return v;
}

std::vector<int64_t> ClipStore::partner_clips() const {
  const std::vector<int32_t> person = impl_->file.read_ints("person"),
                             start = impl_->file.read_ints("start_frame");
  const std::vector<uint8_t> mirrored = impl_->file.read_bytes("mirrored");
  const size_t N = static_cast<size_t>(impl_->count);
  if (person.size() != N || start.size() != N || mirrored.size() != N)
    impl_->file.fail(
        fmt::format("person, start_frame and mirrored hold {}, {} and {} values, but "
                    "the store holds {} clips",
                    person.size(), start.size(), mirrored.size(), N));
  // The clips of one session, frames and mirroring, in their order.
  std::map<std::tuple<std::string, int32_t, uint8_t>, std::vector<int64_t>> same_frames;
  for (size_t i = 0; i < N; ++i)
    same_frames[{impl_->sessions[i], start[i], mirrored[i]}].push_back(static_cast<int64_t>(i));
  std::vector<int64_t> out(N, -1);
  for (const auto& [key, clips] : same_frames) {
    for (int64_t i : clips) {
      int64_t other = -1, others = 0;
      for (int64_t j : clips)
        if (person[j] != person[i]) other = j, ++others;
      if (others == 1) out[i] = other;
    }
  }
  return out;
}

std::vector<const SessionEntry*> split_sessions(const Manifest& manifest, const ClipStore& store,
                                                const std::string& split) {
  std::set<std::string> in_split;
  for (int64_t c = 0; c < store.size(); ++c)
    if (store.splits()[c] == split) in_split.insert(store.sessions()[c]);
  std::vector<const SessionEntry*> out;
  for (const SessionEntry& e : manifest.sessions)
    if (in_split.count(e.id)) out.push_back(&e);
  return out;
}

}  // namespace sa
