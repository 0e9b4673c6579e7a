#include "eval/clip_scores.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "data/motion/motion_ops.h"
#include "eval/intervals.h"
#include "eval/metric_names.h"
#include "eval/metrics.h"

namespace sa::eval {
namespace {

// A 95% interval for a distance between distributions, `value` on all N clips. A bootstrap
// (resampling with replacement) repeats clips, which shrinks the fitted covariance's rank and
// inflates the distance: its percentiles can miss the estimate altogether. Instead: `draws`
// half-samples of floor(N / 2) clips without replacement; the spread of their distances about
// their own mean, scaled by sqrt(m (N - 1) / (N (N - m))) (the variance of an m-of-N sample
// mean without replacement against the N-sample's), is the estimate's; centred on the
// estimate, the lower end clamped at 0 (a distance). Null below 4 clips.
nlohmann::json half_sample_interval(double value, int N, int draws, std::mt19937_64& rng,
                                    const std::function<double(const std::vector<int>&)>& fd) {
  if (N < 4 || draws <= 0) return nullptr;
  const int m = N / 2;
  std::vector<int> all(N);
  for (int i = 0; i < N; ++i) all[i] = i;
  std::vector<double> v;
  for (int b = 0; b < draws; ++b) {
    std::shuffle(all.begin(), all.end(), rng);
    v.push_back(fd(std::vector<int>(all.begin(), all.begin() + m)));
  }
  double mean = 0;
  for (double x : v) mean += x / v.size();
  const double scale = std::sqrt(double(m) * (N - 1) / (double(N) * (N - m)));
  auto q = percentile_interval(v);
  return {std::max(0.0, value + scale * (q[0].get<double>() - mean)),
          value + scale * (q[1].get<double>() - mean)};
}

// NaN as JSON null (a clip without the value).
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

const char* kNeedsTwo =
    "needs both people's motion; no clip of this system has it (one-person sessions)";

}  // namespace

std::vector<Clip> clips_of(const std::string& id, const Motion m[2], const bool has[2],
                           const std::vector<double> onsets[2], const ClipContext& ctx) {
  const EvalConfig& ec = ctx.config.eval;
  const JointSets& js = ctx.js;
  const int q0 = has[0] ? 0 : 1;
  const double fps = m[q0].fps;
  const int K = ec.clip_frames;
  int frames = m[q0].frames;
  for (int q = 0; q < 2; ++q)
    if (has[q]) frames = std::min(frames, m[q].frames);
  const int people = int(has[0]) + int(has[1]);
  BeatAlignOptions bo;
  bo.sigma_s = ec.beat_sigma_s;
  FootSkateOptions fo{ec.contact_height_m, ec.contact_speed_mps};
  std::vector<int> all_joints(m[q0].joints());
  for (int j = 0; j < m[q0].joints(); ++j) all_joints[j] = j;
  std::vector<Clip> out;
  for (int s = 0; people > 0 && s + K <= frames; s += K) {
    Clip c;
    c.id = fmt::format("{}:{}", id, s);
    c.start = s;
    c.has[0] = has[0], c.has[1] = has[1];
    Positions p[2];
    const double w = 1.0 / people;
    for (int q = 0; q < 2; ++q) {
      if (!has[q]) continue;
      Motion clip = slice_motion(m[q], s, K);
      p[q] = positions_of(clip);
      std::vector<double> on;
      for (double t : onsets[q])
        if (t >= s / fps && t < (s + K) / fps) on.push_back(t - s / fps);
      c.beat_align += w * beat_align(motion_beats(p[q], js.upper, fps, bo), on, bo);
      c.foot_skate += w * foot_skate(p[q], js.foot, fps, fo);
      c.kinetic[q] = kinetic_features(p[q], fps);
      c.accel += w * mean_acceleration(p[q], fps);
      c.jerk += w * mean_jerk(p[q], fps);
      c.div_k += w * div_k(clip);
      c.speeds[q] = joint_speeds(p[q], all_joints) * fps;
      c.speed += w * (c.speeds[q].size() ? c.speeds[q].mean() : 0.0);
      c.accel_norms[q] = difference_norms(p[q], fps, 2);
      c.jerk_norms[q] = difference_norms(p[q], fps, 3);
      c.latents.add(ctx.fgd.encode(clip, ctx.forward));
    }
    if (c.dyadic()) {
      c.dmss = dmss(joint_speeds(p[0], js.upper), joint_speeds(p[1], js.upper),
                    DmssOptions{ec.dmss_window, ec.dmss_max_lag});
      c.distances.add(distance_matrices(p[0], p[1], js.key()));
    }
    out.push_back(std::move(c));
  }
  return out;
}

Reference reference_of(const std::vector<Clip>& real) {
  Reference ref;
  std::vector<const Eigen::VectorXd*> rows;
  for (const Clip& c : real) {
    ref.latents.add(c.latents), ref.distances.add(c.distances);
    for (int q = 0; q < 2; ++q)
      if (c.has[q]) rows.push_back(&c.kinetic[q]);
  }
  if (rows.empty()) return ref;
  Eigen::MatrixXd kin(rows.size(), rows[0]->size());
  for (size_t i = 0; i < rows.size(); ++i) kin.row(i) = rows[i]->transpose();
  ref.kinetic_mean = kin.colwise().mean().transpose();
  ref.kinetic_std =
      ((kin.rowwise() - ref.kinetic_mean.transpose()).colwise().squaredNorm() / kin.rows())
          .cwiseSqrt()
          .transpose();
  return ref;
}

namespace {

using PerClip = std::map<std::string, std::vector<double>>;  // NaN: the clip has no value

// The clip means' values per clip, Div_kinetic against the real clips' kinetic statistics
// (each clip the mean of its people's).
PerClip clip_values(const std::vector<Clip>& clips, const Reference& ref) {
  const int N = static_cast<int>(clips.size());
  PerClip per;
  std::vector<int> owner;  // the clip of each kinetic row
  for (int i = 0; i < N; ++i) {
    const Clip& c = clips[i];
    per["beat_align"].push_back(c.beat_align);
    per["foot_skate"].push_back(c.foot_skate);
    per["dmss"].push_back(c.dmss);
    per["speed"].push_back(c.speed);
    per["accel"].push_back(c.accel);
    per["jerk"].push_back(c.jerk);
    per["div_k"].push_back(c.div_k);
    for (int q = 0; q < 2; ++q)
      if (c.has[q]) owner.push_back(i);
  }
  Eigen::MatrixXd kin(owner.size(), ref.kinetic_mean.size());
  for (size_t r = 0, i = 0; i < clips.size(); ++i)
    for (int q = 0; q < 2; ++q)
      if (clips[i].has[q]) kin.row(r++) = clips[i].kinetic[q].transpose();
  const std::vector<double> dk = div_kinetic(kin, ref.kinetic_mean, ref.kinetic_std);
  per["div_kinetic"].assign(N, 0.0);
  std::vector<int> rows_of(N, 0);
  for (size_t r = 0; r < owner.size(); ++r)
    per["div_kinetic"][owner[r]] += dk[r], ++rows_of[owner[r]];
  for (int i = 0; i < N; ++i) per["div_kinetic"][i] /= std::max(1, rows_of[i]);
  return per;
}

// The distances of the whole set and, per clip, the change when the clip is left out,
// FD(all) - FD(all but the clip) (positive: the clip pulls the set away from the real one).
struct Distances {
  GaussianStats lat, dist;
  bool two = false;  // FDD: clips with both people here and in the reference
  double fgd = NAN, fdd = NAN;
};

Distances distances_of(const std::vector<Clip>& clips, const Reference& ref, PerClip& per) {
  Distances d;
  for (const Clip& c : clips) d.lat.add(c.latents), d.dist.add(c.distances);
  d.two = d.dist.n > 0 && ref.distances.n > 0;
  d.fgd = frechet_distance(ref.latents, d.lat);
  d.fdd = d.two ? frechet_distance(ref.distances, d.dist) : NAN;
  const int N = static_cast<int>(clips.size());
  for (int i = 0; i < N && N > 1; ++i) {
    GaussianStats l = d.lat, m = d.dist;
    l.add(clips[i].latents, -1.0);
    per["fgd"].push_back(d.fgd - frechet_distance(ref.latents, l));
    if (!d.two || !clips[i].dyadic()) {
      per["fdd"].push_back(NAN);
      continue;
    }
    m.add(clips[i].distances, -1.0);
    per["fdd"].push_back(d.fdd - frechet_distance(ref.distances, m));
  }
  return d;
}

// The clip means: a bootstrap over the clips that have a value, each metric's from its own
// generator seeded alike (as the interaction metrics'): a metric added or removed leaves every
// other interval as it was.
PerClip bootstrap_means(PerClip& per, int draws, uint64_t seed) {
  PerClip boot;
  for (const MetricName& m : kMotionMetrics) {
    if (!m.clip_mean) continue;
    std::mt19937_64 rng(seed);
    std::vector<double> have;
    for (double v : per[m.key])
      if (std::isfinite(v)) have.push_back(v);
    const int n = static_cast<int>(have.size());
    std::uniform_int_distribution<int> pick(0, std::max(0, n - 1));
    for (int b = 0; b < draws && n > 0; ++b) {
      double sum = 0;
      for (int k = 0; k < n; ++k) sum += have[pick(rng)];
      boot[m.key].push_back(sum / n);
    }
  }
  return boot;
}

// Every motion metric's value, interval and per-clip values.
void add_metric_entries(nlohmann::json& j, PerClip& per, PerClip& boot, const Distances& d) {
  for (const MetricName& m : kMotionMetrics) {
    const std::string k = m.key;
    double value = NAN;
    if (k == "fgd") {
      value = d.fgd;
    } else if (k == "fdd") {
      value = d.fdd;
    } else {
      double sum = 0;
      int n = 0;
      for (double v : per[k])
        if (std::isfinite(v)) sum += v, ++n;
      if (n > 0 || !m.dyadic) value = n ? sum / n : 0.0;
    }
    nlohmann::json pc = nlohmann::json::array();
    for (double v : per[k]) pc.push_back(number_or_null(v));
    j[k] = {
        {"value", number_or_null(value)}, {"ci95", percentile_interval(boot[k])}, {"per_clip", pc}};
    if (m.dyadic && !std::isfinite(value)) j[k]["not_applicable"] = kNeedsTwo;
  }
}

// The distances' intervals: half-samples without replacement (eval/README.md "Clips,
// intervals"), of the latents (FGD) and of the distance matrices (FDD, over the clips with
// both people); and what FGD is made of: the squared distance of the means, and the generated
// latents' spread (covariance trace) against the real ones' (1: as spread; above: more varied
// or noisier).
void add_distance_intervals(nlohmann::json& j, const std::vector<Clip>& clips, const Reference& ref,
                            const Distances& d, int draws, uint64_t seed) {
  auto interval = [&](double value, GaussianStats Clip::*set, const GaussianStats& real,
                      const std::vector<int>& over) {
    std::mt19937_64 rng(seed);
    return half_sample_interval(value, static_cast<int>(over.size()), draws, rng,
                                [&](const std::vector<int>& idx) {
                                  GaussianStats g;
                                  for (int k : idx) g.add(clips[over[k]].*set);
                                  return frechet_distance(real, g);
                                });
  };
  const int N = static_cast<int>(clips.size());
  std::vector<int> every(N), dyadic;
  for (int i = 0; i < N; ++i) {
    every[i] = i;
    if (clips[i].dyadic()) dyadic.push_back(i);
  }
  j["fgd"]["ci95"] = interval(d.fgd, &Clip::latents, ref.latents, every);
  j["fdd"]["ci95"] =
      d.two ? interval(d.fdd, &Clip::distances, ref.distances, dyadic) : nlohmann::json();
  if (N > 1) {
    j["fgd"]["mean_term"] = (ref.latents.mean() - d.lat.mean()).squaredNorm();
    j["fgd"]["spread_ratio"] = d.lat.covariance().trace() / ref.latents.covariance().trace();
  }
}

// Each joint's median speed over every frame of every clip (its people): a rigid whole-body
// shimmer moves all joints alike, limb noise only the limbs.
nlohmann::json joint_speed_medians(const std::vector<Clip>& clips, const Skeleton& skeleton) {
  nlohmann::json medians = nlohmann::json::object();
  for (int jt = 0; jt < skeleton.size() && !clips.empty(); ++jt) {
    std::vector<double> v;
    for (const Clip& c : clips)
      for (int q = 0; q < 2; ++q)
        if (c.has[q])
          v.insert(v.end(), c.speeds[q].col(jt).data(),
                   c.speeds[q].col(jt).data() + c.speeds[q].rows());
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    medians[skeleton.names[jt]] = v[v.size() / 2];
  }
  return medians;
}

}  // namespace

nlohmann::json score(const std::vector<Clip>& clips, const Reference& ref, const Config& config,
                     const Skeleton& skeleton, const JointGroups& groups) {
  PerClip per = clip_values(clips, ref);
  const Distances d = distances_of(clips, ref, per);
  // A fixed seed for every interval: reports reproduce.
  const auto seed = static_cast<uint64_t>(config.eval.seed);
  PerClip boot = bootstrap_means(per, config.eval.bootstrap, seed);
  nlohmann::json j;
  j["clips"] = static_cast<int>(clips.size());
  add_metric_entries(j, per, boot, d);
  add_distance_intervals(j, clips, ref, d, config.eval.bootstrap, seed);
  j["joint_speed_median"] = joint_speed_medians(clips, skeleton);
  std::vector<KinematicsSample> samples;
  std::vector<std::string> sessions;
  for (const Clip& c : clips)
    for (int q = 0; q < 2; ++q)
      if (c.has[q]) {
        samples.push_back({&c.speeds[q], &c.accel_norms[q], &c.jerk_norms[q], c.start});
        sessions.push_back(c.id.substr(0, c.id.rfind(':')));
      }
  j["kinematics"] = kinematics_breakdown(samples, groups, skeleton, config.infer.ddim.hop);
  j["kinematics"]["by_session"] = session_breakdown(samples, sessions, groups, skeleton);
  std::vector<std::string> ids;
  for (const Clip& c : clips) ids.push_back(c.id);
  j["clip_ids"] = ids;
  return j;
}

}  // namespace sa::eval
