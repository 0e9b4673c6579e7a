// The synthetic corpus goes through preprocess and training like any other dataset; its
// words, states and audio agree with each other.
#include "data/dataset/synthetic.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "data/audio/audio_io.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/manifest.h"
#include "data/dataset/preprocess.h"
#include "data/motion/bvh.h"
#include "data/motion/motion_state.h"
#include "tests/test_utils.h"
#include "train/trainer.h"

namespace sa {
namespace {

TEST(SyntheticCorpus, PreprocessesAndTrainsLikeAnyDataset) {
  test::TempDir dir;
  SyntheticOptions o;
  o.sessions = 4;
  o.seconds = 14;
  o.seed = 3;
  const std::string manifest_path = write_synthetic_corpus(dir / "corpus", o);
  Manifest m = read_manifest(manifest_path);
  ASSERT_EQ(m.sessions.size(), 4u);
  EXPECT_EQ(m.length_unit, "m");
  // Words lie inside their speaker's speech: the track is loud there and silent before 0.5 s.
  auto words = nlohmann::json::parse(test::read_text(m.sessions[0].transcript));
  ASSERT_GT(words.size(), 10u);
  Audio a = read_audio(m.sessions[0].people[0].audio);
  EXPECT_NEAR(a.duration(), 14.0, 1e-3);
  for (const auto& w : words) {
    if (w["speaker"] != "a") continue;
    const size_t s = static_cast<size_t>(w["start"].get<double>() * a.sample_rate);
    const size_t e = static_cast<size_t>(w["end"].get<double>() * a.sample_rate);
    float peak = 0;
    for (size_t i = s; i < e; ++i) peak = std::max(peak, std::abs(a.samples[i]));
    EXPECT_GT(peak, 0.01f) << w.dump();
  }
  for (size_t i = 0; i < a.sample_rate / 2; ++i) ASSERT_EQ(a.samples[i], 0.0f);
  // Session 3 sits throughout; the states file says so and the hips are low.
  Motion sit = bvh_to_motion(read_bvh(m.sessions[3].people[0].bvh));
  auto st = read_states_csv(m.sessions[3].people[0].states, sit.fps, sit.frames, 30);
  EXPECT_EQ(st.front(), MotionState::kSit);
  EXPECT_LT(sit.root_positions[0].y(), 0.6);
  // Standing, walking and sitting, the feet stay on the floor (y = 0): on at most 1% of frames
  // does a joint or End Site go under it by more than 0.5 cm (a walk's swinging toe), never by
  // 1 cm, and the toes' End Sites touch it when the feet are flat (1 cm up).
  for (const auto& session : m.sessions)
    for (const auto& person : session.people) {
      const Motion mo = bvh_to_motion(read_bvh(person.bvh));
      const auto pos = world_positions(mo);
      const auto rot = world_rotations(mo);
      const int J = mo.joints();
      double lowest = 1e9;
      int sunk = 0;
      for (int f = 0; f < mo.frames; ++f) {
        double low = 1e9;
        for (int j = 0; j < J; ++j) {
          const size_t i = static_cast<size_t>(f) * J + j;
          low = std::min(low, pos[i].y());
          if (mo.skeleton.end_sites[j])
            low = std::min(low, (pos[i] + rot[i] * *mo.skeleton.end_sites[j]).y());
        }
        sunk += low < -0.005;
        lowest = std::min(lowest, low);
      }
      std::printf("%s: lowest point %.2f cm, %d of %d frames under -0.5 cm\n", person.bvh.c_str(),
                  100 * lowest, sunk, mo.frames);
      EXPECT_LE(sunk, 0.01 * mo.frames) << person.bvh;
      EXPECT_GE(lowest, -0.01) << person.bvh;
      EXPECT_LT(lowest, 0.011) << person.bvh;
    }
  Config c;
  c.data.manifest = manifest_path;
  c.data.store = dir / "store.h5";
  c.data.val_fraction = 0.25, c.data.test_fraction = 0.25;
  c.run.dir = dir / "run";
  c.model.hidden = 64, c.model.blocks = 1, c.model.heads = 4, c.model.ff_mult = 2;
  c.train.batch_size = 8, c.train.steps = 60, c.train.lr = 1e-3, c.train.val_every = 0;
  PreprocessSummary s = preprocess(c);
  EXPECT_EQ(s.sessions, 4);
  EXPECT_EQ(s.motion_dim, 3 * 21 + 6);
  EXPECT_GT(s.clips_per_split["train"], 0);
  EXPECT_GT(s.clips_per_split["test"], 0);
  ClipStore store(c.data.store);
  bool any_sit = false;
  for (uint8_t v : store.states()) any_sit |= v == 2;
  EXPECT_TRUE(any_sit);  // session 3's clips carry state sit, whatever split they fall in
  // Where the partner stands, in each clip's own frame (facing +X): s00 face to face at 1.2 m
  // (ahead, closer while one of them steps forward), s02 side by side (1.2 m to the side,
  // z = -1.2 on the left, mirrored clips on the right; a step forward moves x alone).
  const std::vector<float> xz = store.partner_xz();
  ASSERT_EQ(xz.size(), 2 * static_cast<size_t>(store.size()));
  int face = 0, side = 0;
  for (int64_t i = 0; i < store.size(); ++i) {
    const float x = xz[2 * i], z = xz[2 * i + 1];
    if (store.sessions()[i] == "s00") {
      EXPECT_NEAR(z, 0.0, 1e-4) << i;
      EXPECT_GT(x, 0.69) << i;
      EXPECT_LT(x, 1.2001) << i;
      ++face;
    } else if (store.sessions()[i] == "s02") {
      EXPECT_NEAR(std::abs(z), 1.2, 1e-4) << i;
      EXPECT_LT(std::abs(x), 0.26) << i;
      ++side;
    }
  }
  EXPECT_GT(face, 0);
  EXPECT_GT(side, 0);
  Distributed dist;
  TrainResult first = train_model(c, c.run.dir + "_probe", {}, dist);
  EXPECT_EQ(first.steps, 60);
  EXPECT_LT(first.final_loss, 0.8);  // from ~1 (unit-variance noise) at step 0
}

// --mirror-sessions and --mirror-lag-s: which listeners repeat the speaker's strokes and how
// late. Every other draw stays as it was: the words and the gaze events are the default's.
TEST(SyntheticCorpus, MirroringSessionsAndLagAreChosen) {
  test::TempDir dir;
  auto corpus = [&](const std::string& name, const std::string& sessions, double lag) {
    SyntheticOptions o;
    o.sessions = 3;
    o.seconds = 20;
    o.seed = 5;
    o.mirror_sessions = sessions;
    o.mirror_lag_s = lag;
    const Manifest m = read_manifest(write_synthetic_corpus(dir / name, o));
    std::vector<nlohmann::json> events;
    for (const auto& s : m.sessions)
      events.push_back(nlohmann::json::parse(test::read_text(s.events)));
    return std::make_pair(m, events);
  };
  auto of_type = [](const nlohmann::json& session, const std::string& type) {
    std::vector<nlohmann::json> out;
    for (const auto& e : session["events"])
      if (e["type"] == type) out.push_back(e);
    return out;
  };
  auto mirrors = [&](const nlohmann::json& session) { return of_type(session, "mirror"); };
  const auto [dm, some] = corpus("some", "some", 0);
  const auto [am, all] = corpus("all", "all", 1.5);
  const auto [nm, none] = corpus("none", "none", 0);
  // The default: s01 mirrors at a lag of 1-3 s, s00 and s02 do not.
  EXPECT_FALSE(some[0]["mirroring"].get<bool>());
  ASSERT_TRUE(some[1]["mirroring"].get<bool>());
  EXPECT_FALSE(some[2]["mirroring"].get<bool>());
  ASSERT_FALSE(mirrors(some[1]).empty());
  const double drawn = mirrors(some[1])[0]["lag_s"].get<double>();
  EXPECT_GE(drawn, 1.0);
  EXPECT_LE(drawn, 3.0);
  EXPECT_TRUE(mirrors(some[0]).empty());
  for (size_t s = 0; s < 3; ++s) {
    // all: every session mirrors, every repeat 1.5 s after its stroke.
    EXPECT_TRUE(all[s]["mirroring"].get<bool>()) << s;
    EXPECT_EQ(all[s]["listener"]["mirror_sessions"], "all");
    ASSERT_FALSE(mirrors(all[s]).empty()) << s;
    for (const auto& e : mirrors(all[s])) {
      EXPECT_NEAR(e["lag_s"].get<double>(), 1.5, 1e-12);
      EXPECT_NEAR(e["start"].get<double>() - e["of"].get<double>(), 1.5, 1e-9);
    }
    // none: no session mirrors.
    EXPECT_FALSE(none[s]["mirroring"].get<bool>()) << s;
    EXPECT_TRUE(mirrors(none[s]).empty()) << s;
    // The speech and the gaze are the default corpus's.
    EXPECT_EQ(test::read_text(am.sessions[s].transcript),
              test::read_text(dm.sessions[s].transcript));
    EXPECT_EQ(of_type(all[s], "gaze"), of_type(some[s], "gaze")) << s;
    EXPECT_EQ(of_type(none[s], "nod"), of_type(some[s], "nod")) << s;
  }
}

}  // namespace
}  // namespace sa
