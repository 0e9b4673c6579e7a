// The interaction metrics against known answers: nods in a head-pitch curve, stretches of
// talk, correlation; and on the synthetic corpus, whose events say where each listener looked,
// nodded and mirrored, the metrics find them, and do not find them in unrelated pairs.
#include "eval/interaction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "agent/transcript.h"
#include "data/dataset/manifest.h"
#include "data/dataset/synthetic.h"
#include "data/motion/bvh.h"
#include "data/motion/joint_sets.h"
#include "tests/test_utils.h"

namespace sa::eval {
namespace {

// The corpus's nod: 10° at 2 Hz under a 1 s raised cosine, starting at `at`.
double nod_at(double t, double at) {
  if (t < at || t > at + 1) return 0;
  return 10 * std::sin(2 * M_PI * 2 * (t - at)) * (0.5 - 0.5 * std::cos(2 * M_PI * (t - at)));
}

TEST(Interaction, NodsAreDipsAtOneToThreeHertzNotBeatsOrDrift) {
  const double fps = 30;
  std::vector<double> pitch;
  for (int f = 0; f < 8 * 30; ++f) {
    const double t = f / fps;
    double v = nod_at(t, 1.0) + nod_at(t, 5.0);
    if (t >= 3 && t <= 3.3) v += 4 * (0.5 - 0.5 * std::cos(2 * M_PI * (t - 3) / 0.3));  // a beat
    v += 10 * std::clamp((t - 6) / 2, 0.0, 1.0);  // the head lowered slowly, 10° over 2 s
    pitch.push_back(v);
  }
  const auto nods = detect_nods(pitch, fps);
  ASSERT_EQ(nods.size(), 2u);
  // The start: the highest point before the deep dip (the upward swing at 0.375 s).
  EXPECT_NEAR(nods[0], 1.375, 0.05);
  EXPECT_NEAR(nods[1], 5.375, 0.05);
  // Slower than 1 Hz is no nod: the same shape stretched four times.
  std::vector<double> slow;
  for (int f = 0; f < 8 * 30; ++f) slow.push_back(nod_at(f / fps / 4, 0.5));
  EXPECT_TRUE(detect_nods(slow, fps).empty());
}

TEST(Interaction, TalkingFramesJoinCloseWords) {
  const std::vector<TimedSpan> words = {{0, 0.0, 0.5}, {0, 0.6, 1.0}, {1, 1.0, 1.5}, {0, 2.0, 2.5}};
  const auto a = talking_frames(words, 0, 30, 10, 0.3);
  for (int f = 0; f < 30; ++f) EXPECT_EQ(a[f], (f < 10 || (f >= 20 && f < 25)) ? 1 : 0) << f;
  const auto b = talking_frames(words, 1, 30, 10, 0.3);
  for (int f = 0; f < 30; ++f) EXPECT_EQ(b[f], f >= 10 && f < 15 ? 1 : 0) << f;
}

TEST(Interaction, NodRecallAndItsChanceByShiftedNods) {
  // Events at 1, 3 and 7 s of a clip [0, 10); nods at 1.3 and 7.5 s: two of three within 0.6 s.
  const std::vector<double> events = {1.0, 3.0, 7.0}, nods = {1.3, 7.5};
  Recall r = nod_event_recall(nods, events, 0, 10, 0.6);
  EXPECT_EQ(r.events, 3);
  EXPECT_EQ(r.matched, 2);
  // Shifted by 2 s round the clip: 3.3 (0.3 from 3.0) and 9.5: one.
  r = nod_event_recall(nods, events, 0, 10, 0.6, 2.0);
  EXPECT_EQ(r.matched, 1);
  // Shifted by 3 s: 4.3 and 0.5 (wrapped; 0.5 from 1.0): one. Outside the clip: not counted.
  EXPECT_EQ(nod_event_recall(nods, events, 0, 10, 0.6, 3.0).matched, 1);
  EXPECT_EQ(nod_event_recall(nods, {12.0}, 0, 10, 0.6).events, 0);
}

TEST(Interaction, StrokesAreTheHandsPeaksWithoutAFasterOneNear) {
  // 10 fps (0.3 s: 3 frames). A peak at frame 3; peaks at 10 and 12, 2 frames apart: the faster
  // (12) alone; peaks at 18 and 22, 4 apart, the speed above the threshold between them: both;
  // 0.49 m/s under the threshold; a peak on the last frame.
  std::vector<double> v(30, 0.1);
  v[2] = 0.6, v[3] = 1.2, v[4] = 0.7;
  v[10] = 0.9, v[11] = 0.6, v[12] = 1.5, v[13] = 0.5;
  v[18] = 1.0, v[19] = 0.8, v[20] = 0.7, v[21] = 0.8, v[22] = 1.1;
  v[25] = 0.49;
  v[28] = 0.6, v[29] = 0.9;
  const std::vector<double> strokes = detect_strokes(v, 10);
  const std::vector<double> want = {0.3, 1.2, 1.8, 2.2, 2.9};
  ASSERT_EQ(strokes.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(strokes[i], want[i], 1e-12) << i;
  EXPECT_TRUE(detect_strokes(std::vector<double>(10, 0.3), 10).empty());
}

TEST(Interaction, PhraseEndsAreTheEndsOfLongEnoughTalk) {
  std::vector<uint8_t> talking(90, 0);
  for (int f = 10; f < 40; ++f) talking[f] = 1;  // 1 s of talk ending at 40 / 30 s
  for (int f = 50; f < 55; ++f) talking[f] = 1;  // a 0.17-s "mhm": too short
  for (int f = 70; f < 90; ++f) talking[f] = 1;  // talk to the end: ends there
  const auto ends = phrase_ends(talking, 30, 0.6);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_NEAR(ends[0], 40 / 30.0, 1e-12);
  EXPECT_NEAR(ends[1], 3.0, 1e-12);
}

TEST(Interaction, CorrelationKnownAnswers) {
  Eigen::VectorXd a(5), b(5);
  a << 1, 2, 3, 4, 5;
  b << 9, 2, 4, 6, 8;
  EXPECT_NEAR(correlation(a, 0, b, 1, 4), 1.0, 1e-12);
  EXPECT_NEAR(correlation(a, 0, -b, 1, 4), -1.0, 1e-12);
  EXPECT_EQ(correlation(a, 0, Eigen::VectorXd::Constant(5, 2.0), 0, 5), 0.0);
  EXPECT_EQ(correlation(a, 3, b, 0, 4), 0.0);  // out of range
}

struct Corpus {
  Manifest manifest;
  std::vector<std::array<Motion, 2>> motion;
  std::vector<nlohmann::json> events;
  std::vector<std::vector<TimedSpan>> words;
};

Corpus corpus(const std::string& dir) {
  SyntheticOptions o;
  o.sessions = 3;
  o.seconds = 30;
  Corpus c;
  c.manifest = read_manifest(write_synthetic_corpus(dir, o));
  for (const SessionEntry& e : c.manifest.sessions) {
    c.motion.push_back(
        {bvh_to_motion(read_bvh(e.people[0].bvh)), bvh_to_motion(read_bvh(e.people[1].bvh))});
    c.events.push_back(nlohmann::json::parse(test::read_text(e.events)));
    std::vector<TimedSpan> w;
    for (const auto& x : read_transcript(e.transcript).words)
      w.push_back({x.speaker, x.start, x.end});
    c.words.push_back(w);
  }
  return c;
}

InteractionInput input(const Corpus& c, size_t s, const Motion& a, const Motion& b, bool events) {
  InteractionInput in;
  in.id = c.manifest.sessions[s].id;
  in.motion[0] = &a, in.motion[1] = &b;
  for (int p = 0; p < 2; ++p) {
    in.talking[p] = talking_frames(c.words[s], p, a.frames, a.fps, 0.3);
    if (!events) continue;
    in.nod_events[p] = read_nod_events(c.manifest.sessions[s].events, p);
    in.mirror_events[p] = read_mirror_events(c.manifest.sessions[s].events, p);
  }
  return in;
}

double mean_of(const std::vector<InteractionClip>& clips, double InteractionClip::*f) {
  double s = 0;
  int n = 0;
  for (const auto& c : clips)
    if (!std::isnan(c.*f)) s += c.*f, ++n;
  return n ? s / n : NAN;
}

TEST(Interaction, TheCorpusListenersAreFoundAndUnrelatedPairsAreNot) {
  test::TempDir dir;
  const Corpus c = corpus(dir / "corpus");
  const Skeleton& sk = c.motion[0][0].skeleton;
  const JointSets js = joint_sets(sk);
  const Eigen::Vector3d forward(0, 0, 1);
  // s02 stands side by side: the partner 90° off each body's forward.
  ASSERT_EQ(c.events[2]["formation"], "side_by_side");
  EXPECT_NEAR(c.events[2]["people"]["a"]["partner_bearing_deg"].get<double>(), 90, 1e-9);
  const auto own =
      interaction_clips(input(c, 2, c.motion[2][0], c.motion[2][1], true), js, forward, 150);
  ASSERT_EQ(own.size(), 6u);
  // Listeners turn 85% of 90° once turned (0.3-0.7 s after the partner starts, eased over
  // 0.5 s): most listening frames, not all.
  const double gaze = mean_of(own, &InteractionClip::gaze);
  EXPECT_GT(gaze, 0.7);
  EXPECT_LT(mean_of(own, &InteractionClip::gaze_angle), 25);
  EXPECT_NEAR(mean_of(own, &InteractionClip::nod_recall), 1.0, 0.05);  // every nod event found
  // ... far above what the same nods at other times of the clip would find.
  EXPECT_LT(mean_of(own, &InteractionClip::nod_recall_chance), 0.6);
  EXPECT_GT(mean_of(own, &InteractionClip::listening_nod_rate), 0.0);
  EXPECT_GT(mean_of(own, &InteractionClip::nods_listening), 0.95);
  // A of s02 with B of s01 where s02's B stood: A still turns, but not when this B talks.
  Motion b = c.motion[1][1];
  place_like(b, c.motion[2][1], forward);
  // On the floor where s02's B stood (its own height kept: a walker's toe lifts it by mm).
  const Eigen::Vector3d moved = b.root_positions[0] - c.motion[2][1].root_positions[0];
  EXPECT_NEAR(Eigen::Vector2d(moved.x(), moved.z()).norm(), 0, 1e-9);
  InteractionInput pair = input(c, 2, c.motion[2][0], b, false);
  pair.talking[1] = talking_frames(c.words[1], 1, b.frames, b.fps, 0.3);
  const auto unrelated = interaction_clips(pair, js, forward, 150);
  EXPECT_LT(mean_of(unrelated, &InteractionClip::gaze), gaze - 0.3);
  EXPECT_TRUE(std::isnan(mean_of(unrelated, &InteractionClip::nod_recall)));  // no events
  // s01 mirrors: the imitation lag found is the corpus's, and the correlation is clear.
  ASSERT_TRUE(c.events[1]["mirroring"].get<bool>());
  double lag = 0;
  for (const auto& e : c.events[1]["events"])
    if (e["type"] == "mirror") lag = e["lag_s"].get<double>();
  ASSERT_GT(lag, 0.99);
  const auto mirrored =
      interaction_clips(input(c, 1, c.motion[1][0], c.motion[1][1], true), js, forward, 150);
  EXPECT_NEAR(std::abs(mean_of(mirrored, &InteractionClip::imitation_lag_s)), lag, 0.15);
  EXPECT_GT(mean_of(mirrored, &InteractionClip::imitation), 0.3);
  // Every mirror event of the corpus is a stroke of the listener's hands; the same strokes moved
  // round the clip find fewer; a session that does not mirror has no mirror events.
  int mirrors = 0;
  for (const auto& e : c.events[1]["events"]) mirrors += e["type"] == "mirror";
  ASSERT_GT(mirrors, 0);
  EXPECT_EQ(read_mirror_events(c.manifest.sessions[1].events, 0).size() +
                read_mirror_events(c.manifest.sessions[1].events, 1).size(),
            static_cast<size_t>(mirrors));
  EXPECT_NEAR(mean_of(mirrored, &InteractionClip::mirror_recall), 1.0, 1e-9);
  EXPECT_LT(mean_of(mirrored, &InteractionClip::mirror_recall_chance), 0.9);
  ASSERT_FALSE(c.events[2]["mirroring"].get<bool>());
  EXPECT_TRUE(std::isnan(mean_of(own, &InteractionClip::mirror_recall)));
  // Both people held in their first pose: the events are there, no stroke meets them.
  auto held = [](Motion m) {
    for (int f = 0; f < m.frames; ++f)
      for (int j = 0; j < m.joints(); ++j) m.rot(f, j) = m.rot(0, j);
    for (auto& r : m.root_positions) r = m.root_positions[0];
    return m;
  };
  const Motion still_a = held(c.motion[1][0]), still_b = held(c.motion[1][1]);
  const auto frozen = interaction_clips(input(c, 1, still_a, still_b, true), js, forward, 150);
  EXPECT_NEAR(mean_of(frozen, &InteractionClip::mirror_recall), 0.0, 1e-9);
  // The scores: values with intervals that hold them.
  const nlohmann::json j = interaction_score(own, 200, 1);
  for (const char* k : {"gaze_at_partner", "nod_rate_per_min", "nod_recall", "imitation"}) {
    ASSERT_TRUE(j[k]["ci95"].is_array()) << k;
    EXPECT_LE(j[k]["ci95"][0].get<double>(), j[k]["value"].get<double>()) << k;
    EXPECT_GE(j[k]["ci95"][1].get<double>(), j[k]["value"].get<double>()) << k;
  }
}

}  // namespace
}  // namespace sa::eval
