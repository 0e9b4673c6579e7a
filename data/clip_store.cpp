#include "data/clip_store.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "data/hdf5_file.h"

namespace sa {

Skeleton store_skeleton(const StoreMeta& m) {
  Skeleton s;
  s.names = m.joint_names;
  s.parents.assign(m.parents.begin(), m.parents.end());
  for (size_t j = 0; j < m.joint_names.size(); ++j) {
    s.offsets.emplace_back(m.offsets[3 * j], m.offsets[3 * j + 1], m.offsets[3 * j + 2]);
    s.end_sites.emplace_back();
  }
  return s;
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
        sum(m.motion_dim, 0.0),
        sum_sq(m.motion_dim, 0.0) {}

  StoreMeta meta;
  h5::File file;
  h5::AppendableDataset motion, audio_self, audio_partner, state, session, person, mirrored,
      start_frame, split;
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
  s.file.write_attr(
      "feature_layout",
      std::string("per frame: J x 3 exponential maps (joint_names order, root first), "
                  "root position (3, m), root displacement since the previous frame "
                  "(3, m); Y up; each clip starts at x=z=0 facing +X"));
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
    auto md = file.dims("motion"), ad = file.dims("audio_self");
    if (md.size() != 3 || ad.size() != 3) file.fail("motion and audio_self must be [N, K, *]");
    count = static_cast<int64_t>(md[0]);
    meta.motion_dim = static_cast<int>(md[2]);
    meta.audio_dim = static_cast<int>(ad[2]);
    splits = file.read_strings("split");
    sessions = file.read_strings("session");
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

}  // namespace sa
