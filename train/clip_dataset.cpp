#include "train/clip_dataset.h"

#include <torch/torch.h>

#include <fmt/format.h>

#include "core/log.h"
#include "model/condition_encoder.h"
#include "train/normalisation.h"

namespace sa {

struct ClipDataset::Impl {
  explicit Impl(const std::string& path) : store(path) {}
  ClipStore store;
  std::vector<uint8_t> states;
  std::vector<float> partner;         // [N, 3] partner_position_features, NaN: no partner
  std::vector<int64_t> partner_clip;  // [N] ClipStore::partner_clips
  at::Tensor mean, std;
  at::Tensor motion, audio_self, audio_partner;  // [N, K, *] when cached
  bool cached = false;

  at::Tensor rows(const std::string& name, int64_t i, int64_t width) const {
    const int64_t K = store.meta().clip_frames;
    auto v = store.read_rows(name, i, 1);
    return torch::from_blob(v.data(), {K, width}, torch::kFloat32).clone();
  }
  // The clips' normalised motion [B, K, D].
  at::Tensor motion_of(const std::vector<int64_t>& idx) const {
    if (cached) return motion.index_select(0, torch::tensor(idx, torch::kLong));
    std::vector<at::Tensor> mo;
    for (int64_t i : idx) mo.push_back((rows("motion", i, store.meta().motion_dim) - mean) / std);
    return torch::stack(mo);
  }
};

ClipDataset::ClipDataset(const std::string& store, int cache_mb, const std::string& normalisation,
                         double std_floor)
    : impl_(std::make_unique<Impl>(store)) {
  Impl& s = *impl_;
  const StoreMeta& m = s.store.meta();
  s.states = s.store.states();
  s.partner_clip = s.store.partner_clips();
  const std::vector<float> xz = s.store.partner_xz();
  for (size_t i = 0; i + 1 < xz.size(); i += 2) {
    if (std::isnan(xz[i]) || std::isnan(xz[i + 1])) {
      s.partner.insert(s.partner.end(), 3, std::nanf(""));
    } else {
      const auto f = partner_position_features(xz[i], xz[i + 1]);
      s.partner.insert(s.partner.end(), f.begin(), f.end());
    }
  }
  auto mean = s.store.motion_mean();
  auto stdev = normalisation_std(s.store.motion_std(), normalisation, std_floor);
  s.mean = torch::tensor(mean);
  s.std = torch::tensor(stdev);
  const int64_t N = s.store.size(), K = m.clip_frames;
  double mb = double(N) * K * (m.motion_dim + 2 * m.audio_dim) * 4 / 1e6;
  if (mb <= cache_mb) {
    auto load = [&](const std::string& name, int64_t width) {
      auto v = s.store.read_rows(name, 0, N);
      return torch::from_blob(v.data(), {N, K, width}, torch::kFloat32).clone();
    };
    s.motion = (load("motion", m.motion_dim) - s.mean) / s.std;
    s.audio_self = load("audio_self", m.audio_dim);
    s.audio_partner = load("audio_partner", m.audio_dim);
    s.cached = true;
  }
  log::info("clip store {}: {} clips of {} frames, D={} A={}{}", store, N, K, m.motion_dim,
            m.audio_dim, s.cached ? fmt::format(", {:.0f} MB in memory", mb) : ", read per batch");
}

ClipDataset::~ClipDataset() = default;
const StoreMeta& ClipDataset::meta() const { return impl_->store.meta(); }
int64_t ClipDataset::size() const { return impl_->store.size(); }
const at::Tensor& ClipDataset::mean() const { return impl_->mean; }
const at::Tensor& ClipDataset::std() const { return impl_->std; }

std::vector<int64_t> ClipDataset::indices(const std::string& split) const {
  std::vector<int64_t> out;
  const auto& splits = impl_->store.splits();
  for (size_t i = 0; i < splits.size(); ++i) {
    if (splits[i] == split) out.push_back(static_cast<int64_t>(i));
  }
  return out;
}

TrainBatch ClipDataset::batch(const std::vector<int64_t>& idx, bool partner_motion) const {
  const Impl& s = *impl_;
  const StoreMeta& m = s.store.meta();
  const int64_t K = m.clip_frames;
  TrainBatch b;
  if (partner_motion) {
    // The partner's clips, each clip itself where it has none (then zeroed and flagged).
    std::vector<int64_t> other;
    std::vector<uint8_t> has;
    for (int64_t i : idx) {
      const int64_t j = s.partner_clip[static_cast<size_t>(i)];
      other.push_back(j >= 0 ? j : i);
      has.push_back(j >= 0);
    }
    b.has_partner_motion = torch::tensor(has).to(torch::kBool);
    b.partner_motion = s.motion_of(other) * b.has_partner_motion.view({-1, 1, 1});
  }
  b.motion = s.motion_of(idx);
  if (s.cached) {
    auto index = torch::tensor(idx, torch::kLong);
    b.audio_self = s.audio_self.index_select(0, index);
    b.audio_partner = s.audio_partner.index_select(0, index);
  } else {
    std::vector<at::Tensor> as, ap;
    for (int64_t i : idx) {
      as.push_back(s.rows("audio_self", i, m.audio_dim));
      ap.push_back(s.rows("audio_partner", i, m.audio_dim));
    }
    b.audio_self = torch::stack(as);
    b.audio_partner = torch::stack(ap);
  }
  std::vector<int64_t> st;
  st.reserve(idx.size() * K);
  for (int64_t i : idx)
    st.insert(st.end(), s.states.begin() + i * K, s.states.begin() + (i + 1) * K);
  b.state = torch::tensor(st, torch::kLong).view({static_cast<int64_t>(idx.size()), K});
  std::vector<float> pp;
  for (int64_t i : idx)
    pp.insert(pp.end(), s.partner.begin() + 3 * i, s.partner.begin() + 3 * i + 3);
  b.partner = torch::tensor(pp).view({static_cast<int64_t>(idx.size()), 3});
  return b;
}

}  // namespace sa
