// train-fgd and evaluate end to end on a small dataset: copies of the real test sessions
// score near the real row; perturbed copies score worse, FGD and FDD growing with the
// perturbation.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include "core/config.h"
#include "data/dataset/preprocess.h"
#include "data/motion/bvh.h"
#include "data/motion/motion_ops.h"
#include "eval/fgd.h"
#include "eval/metric_names.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/test_utils.h"

namespace sa::eval {
namespace {

// Writes session `id`'s real BVH pair into `dir/id/`, with rotation noise of `sigma_deg` and
// person B shifted by `shift_m` along x: in the dataset's own unit and rate (cm, 60 fps), or
// in metres at 30 fps.
void write_generated(const std::string& data, const std::string& dir, const std::string& id,
                     double sigma_deg, double shift_m, uint64_t seed, bool source_unit) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  for (const char* p : {"a", "b"}) {
    Bvh bvh = read_bvh(data + "/" + id + "_" + p + ".bvh");
    for (int f = 0; f < bvh.frames; ++f) {
      double* v = bvh.values.data() + static_cast<size_t>(f) * bvh.channel_count;
      for (int c = 3; c < bvh.channel_count; ++c) v[c] += sigma_deg * g(rng);
      if (p[0] == 'b') v[0] += 100 * shift_m * (1 + 0.5 * std::sin(0.05 * f));
    }
    Motion m = bvh_to_motion(bvh);
    if (!source_unit) scale_motion(m, 0.01), m = resample(m, 30);
    write_bvh(dir + "/" + id + "/person_" + p + ".bvh", motion_to_bvh(m, parse_euler_order("ZXY")));
  }
}

TEST(Evaluate, RanksPerturbedSystemsAndWritesReports) {
  test::TempDir dir;
  Config c;
  c.data.manifest = test::make_generic_dataset(dir / "data", 4);
  c.data.store = dir / "store.h5";
  c.data.val_fraction = 0, c.data.test_fraction = 0.25;
  c.run.dir = dir / "run";
  c.eval.clip_frames = 60, c.eval.fgd_window = 30, c.eval.fgd_hop = 10;
  c.eval.fgd_steps = 300, c.eval.fgd_latent = 16, c.eval.bootstrap = 200;
  preprocess(c);
  const std::string cfg = dir / "c.yaml";
  test::write_text(cfg, dump_config(c));
  auto r = test::run_shell(test::cli() + " train-fgd --config " + cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("reconstruction MSE"), std::string::npos);
  FgdExtractor fgd(dir / "run/fgd_extractor.pt");
  EXPECT_LT(fgd.info().reconstruction_mse, fgd.info().baseline_mse);
  std::string generated;
  const double levels[][2] = {{0, 0}, {3, 0.1}, {10, 0.3}};
  for (int k = 0; k < 3; ++k) {
    std::string sys = dir / ("sys" + std::to_string(k));
    for (const char* id : {"s00", "s01", "s02", "s03"})
      write_generated(dir / "data", sys, id, levels[k][0], levels[k][1], 11 + k, k < 2);
    generated += " --generated " + sys;
  }
  r = test::run_shell(test::cli() + " evaluate --config " + cfg + generated + " --out " +
                      (dir / "report"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Each folder's unit from its bones: the copies in the dataset's cm, the last in metres.
  EXPECT_NE(r.output.find("sys0: lengths read in cm"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sys2: lengths read in m "), std::string::npos) << r.output;
  auto j = nlohmann::json::parse(test::read_text(dir / "report/metrics.json"));
  ASSERT_EQ(j["systems"].size(), 4u);  // real + three
  EXPECT_EQ(j["systems"][0]["name"], "real");
  EXPECT_EQ(j["sessions"].size(), 1u);
  const auto& exact = j["systems"][1];
  EXPECT_EQ(exact["clips"], 4);  // 240 frames / 60
  for (const char* m : {"fgd", "beat_align", "fdd", "dmss", "div_k", "foot_skate"}) {
    ASSERT_TRUE(exact.contains(m)) << m;
    EXPECT_EQ(exact[m]["per_clip"].size(), 4u) << m;
    ASSERT_TRUE(exact[m]["ci95"].is_array()) << m;
    EXPECT_LE(exact[m]["ci95"][0].get<double>(), exact[m]["ci95"][1].get<double>()) << m;
  }
  // Every interval holds its estimate (FGD and FDD from half-samples, not a bootstrap whose
  // repeated clips inflate the distance), every system, every metric that has one, the
  // interaction metrics too.
  int intervals = 0;
  auto check = [&](const nlohmann::json& metrics, const std::string& who) {
    for (const auto& [name, m] : metrics.items()) {
      if (!m.is_object() || !m.contains("ci95") || m["ci95"].is_null()) continue;
      const double v = m["value"].get<double>();
      EXPECT_LE(m["ci95"][0].get<double>(), v + 1e-12) << who << " " << name;
      EXPECT_GE(m["ci95"][1].get<double>(), v - 1e-12) << who << " " << name;
      ++intervals;
    }
  };
  for (const auto& sys : j["systems"]) {
    check(sys, sys["name"]);
    ASSERT_TRUE(sys.contains("interaction")) << sys["name"];
    check(sys["interaction"], sys["name"].get<std::string>() + " interaction");
  }
  EXPECT_GT(intervals, 30);  // 6 + 3 x 8 of the motion metrics, and the interaction ones
  // The exact copy matches the real row; FGD and FDD grow with the perturbation.
  EXPECT_NEAR(exact["fgd"]["value"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(exact["fdd"]["value"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(exact["dmss"]["value"].get<double>(), j["systems"][0]["dmss"]["value"].get<double>(),
              1e-9);
  double fgd_last = -1, fdd_last = -1;
  for (int k = 1; k <= 3; ++k) {
    const double fgd_k = j["systems"][k]["fgd"]["value"].get<double>();
    const double fdd_k = j["systems"][k]["fdd"]["value"].get<double>();
    EXPECT_GT(fgd_k, fgd_last) << k;
    EXPECT_GT(fdd_k, fdd_last) << k;
    fgd_last = fgd_k, fdd_last = fdd_k;
  }
  // GENEA's Hellinger distances without --genea: in the main table, near 0 for the copy, growing
  // with the perturbation; GENEA's whole section only with --genea.
  const auto& hg = j["genea"]["systems"];
  ASSERT_EQ(hg.size(), j["systems"].size());
  for (size_t i = 1; i < hg.size(); ++i)
    ASSERT_TRUE(hg[i]["hellinger_velocity"].is_number())
        << i << ": " << hg[i].dump().substr(0, 300);
  EXPECT_LT(hg[1]["hellinger_velocity"].get<double>(), 0.01);
  EXPECT_GT(hg[3]["hellinger_velocity"].get<double>(), hg[2]["hellinger_velocity"].get<double>());
  EXPECT_GT(hg[2]["hellinger_acceleration"].get<double>(), 0.0);
  // The noisiest system's accelerations all lie past GENEA's last bin (49 cm/s²): no
  // distribution to compare, a dash in the table.
  EXPECT_TRUE(hg[3]["hellinger_acceleration"].is_null());
  // Broken down: the exact copy has the real share of joints at rest and no distance moving;
  // the noise moves every joint (no share at rest) and parts the moving histograms too.
  EXPECT_DOUBLE_EQ(hg[1]["first_bin_share_velocity"].get<double>(),
                   hg[0]["first_bin_share_velocity"].get<double>());
  EXPECT_LT(hg[1]["hellinger_moving_velocity"].get<double>(), 0.01);
  EXPECT_LE(hg[2]["first_bin_share_velocity"].get<double>(),
            hg[0]["first_bin_share_velocity"].get<double>());
  EXPECT_GT(hg[2]["hellinger_moving_velocity"].get<double>(), 1e-3);
  EXPECT_TRUE(hg[0]["split_half_hellinger_moving_velocity"].is_number());
  std::string md = test::read_text(dir / "report/metrics.md");
  std::printf("%s\n", md.substr(0, md.find("\nValues")).c_str());
  EXPECT_NE(md.find("| Hellinger velocity ↓ | Hellinger acceleration ↓ |\n"), std::string::npos);
  EXPECT_NE(md.find(fmt::format(" {:.3f} | – |\n", hg[3]["hellinger_velocity"].get<double>())),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("## GENEA's numerical evaluation"), std::string::npos);
  EXPECT_NE(md.find("### Where the Hellinger distances come from"), std::string::npos);
  // The hands' strokes per session, the exact copy at 1x its session's real speed.
  const size_t hands = md.find("| session | system | hands speed | p90 | p95 |");
  ASSERT_NE(hands, std::string::npos) << md;
  const size_t copy_row =
      md.find(fmt::format("| {} | sys0 | ", j["sessions"][0].get<std::string>()), hands);
  ASSERT_NE(copy_row, std::string::npos) << md;
  const std::string line = md.substr(copy_row, md.find('\n', copy_row) - copy_row);
  int at_real = 0;
  for (size_t at = line.find("(1.00×)"); at != std::string::npos; at = line.find("(1.00×)", at + 1))
    ++at_real;
  EXPECT_EQ(at_real, 3) << line;  // the mean, p90 and p95 at the real session's
  EXPECT_NE(md.find("| sys2 | 4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("`dmss_window`: 30"), std::string::npos) << md;
  // A missing session folder is named in one line.
  r = test::run_shell(test::cli() + " evaluate --config " + cfg + " --generated " +
                      (dir / "nothing") + " --out " + (dir / "r2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("missing (the test split holds session"), std::string::npos) << r.output;
  // The unit given wrongly (cm files read as metres) scores far worse than the copy.
  r = test::run_shell(test::cli() + " evaluate --config " + cfg + " --generated " + (dir / "sys0") +
                      " --length-unit m --out " + (dir / "r3"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto wrong = nlohmann::json::parse(test::read_text(dir / "r3/metrics.json"));
  EXPECT_GT(wrong["systems"][1]["fgd"]["value"].get<double>(), 10 * fgd_last);
  // generate's raw/ output (the network's frames before the output filters) beside a folder's
  // own is scored as `NAME raw`, after every folder's own row; two folders of one name are told
  // apart by their paths.
  {
    const std::string sid = j["sessions"][0].get<std::string>();
    write_generated(dir / "data", dir / "noisy", sid, 10, 0.3, 21, true);
    std::filesystem::create_directories(dir / ("sys0/" + sid + "/raw"));
    std::filesystem::create_directories(dir / ("again/sys0/" + sid));
    for (const char* p : {"a", "b"}) {
      const std::string f = std::string("/person_") + p + ".bvh";
      std::filesystem::copy_file(dir / ("noisy/" + sid + f), dir / ("sys0/" + sid + "/raw" + f));
      std::filesystem::copy_file(dir / ("sys0/" + sid + f), dir / ("again/sys0/" + sid + f));
    }
    r = test::run_shell(test::cli() + " evaluate --config " + cfg + " --generated " +
                        (dir / "sys0") + " --generated " + (dir / "again/sys0") + " --out " +
                        (dir / "r4"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto raw = nlohmann::json::parse(test::read_text(dir / "r4/metrics.json"))["systems"];
    ASSERT_EQ(raw.size(), 4u);  // real, sys0, again/sys0, sys0 raw
    EXPECT_EQ(raw[1]["name"], (dir / "sys0"));
    EXPECT_EQ(raw[2]["name"], (dir / "again/sys0"));
    EXPECT_EQ(raw[3]["name"], (dir / "sys0") + " raw");
    EXPECT_EQ(raw[3]["output"], "raw");
    EXPECT_NEAR(raw[1]["fgd"]["value"].get<double>(), 0.0, 1e-6);  // the exact copy
    EXPECT_GT(raw[3]["fgd"]["value"].get<double>(), raw[1]["fgd"]["value"].get<double>() + 1e-3);
    EXPECT_NE(test::read_text(dir / "r4/metrics.md").find("sys0 raw | 4 |"), std::string::npos);
    // With --pool, folders of one name are samplings of one system: its row is scored over
    // both folders' clips (a clip mean: the mean of the two folders' own, 4 clips each), and
    // each folder alone is what evaluate gives it without --pool. A raw row needs every
    // sampling's raw/ (other/sys0 has none).
    std::filesystem::create_directories(dir / ("other/sys0/" + sid));
    for (const char* p : {"a", "b"}) {
      const std::string f = std::string("/person_") + p + ".bvh";
      std::filesystem::copy_file(dir / ("noisy/" + sid + f), dir / ("other/sys0/" + sid + f));
    }
    r = test::run_shell(test::cli() + " evaluate --config " + cfg + " --generated " +
                        (dir / "sys0") + " --generated " + (dir / "noisy") + " --out " +
                        (dir / "alone"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = test::run_shell(test::cli() + " evaluate --pool --config " + cfg + " --generated " +
                        (dir / "sys0") + " --generated " + (dir / "other/sys0") + " --out " +
                        (dir / "pooled"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto alone = nlohmann::json::parse(test::read_text(dir / "alone/metrics.json"));
    const auto pooled = nlohmann::json::parse(test::read_text(dir / "pooled/metrics.json"));
    ASSERT_EQ(pooled["systems"].size(), 2u);  // real and the pooled sys0, no raw row
    const auto &both = pooled["systems"][1], &a0 = alone["systems"][1], &a1 = alone["systems"][2];
    EXPECT_EQ(both["name"], "sys0");
    EXPECT_EQ(both["clips"], 8);
    for (const char* m : {"speed", "accel", "jerk", "foot_skate"})
      EXPECT_NEAR(both[m]["value"].get<double>(),
                  (a0[m]["value"].get<double>() + a1[m]["value"].get<double>()) / 2, 1e-9)
          << m;
    EXPECT_EQ(both["kinematics"]["by_session"][sid]["person_clips"].get<int>(),
              2 * a0["kinematics"]["by_session"][sid]["person_clips"].get<int>());
    // The pooled FGD lies between the exact copy's (0) and the noisy folder's.
    EXPECT_GT(both["fgd"]["value"].get<double>(), 1e-3);
    EXPECT_LT(both["fgd"]["value"].get<double>(), a1["fgd"]["value"].get<double>());
    ASSERT_EQ(both["samplings"].size(), 2u);
    for (int i = 0; i < 2; ++i) {
      const auto& one = both["samplings"][i];
      const auto& own = i ? a1 : a0;
      EXPECT_EQ(one["clips"], 4);
      EXPECT_NEAR(one["fgd"].get<double>(), own["fgd"]["value"].get<double>(), 1e-9) << i;
      EXPECT_NEAR(one["jerk_ratio_to_real"].get<double>(),
                  own["jerk"]["ratio_to_real"].get<double>(), 1e-9)
          << i;
      EXPECT_NEAR(one["hands_speed_p90_ratio_to_real"].get<double>(),
                  own["kinematics"]["by_group"]["hands"]["speed_p90_ratio_to_real"].get<double>(),
                  1e-9)
          << i;
    }
    // Each sampling's imitation lag of the session, under its own name.
    const auto& lags = both["interaction"]["imitation_lag_s"];
    for (int i = 0; i < 2; ++i) {
      const auto& own = (i ? a1 : a0)["interaction"]["imitation_lag_s"];
      ASSERT_TRUE(own.contains(sid)) << own.dump();
      EXPECT_EQ(lags[sid + "@" + std::to_string(i)], own[sid]) << lags.dump();
    }
    EXPECT_FALSE(lags.contains(sid)) << lags.dump();
    const std::string pmd = test::read_text(dir / "pooled/metrics.md");
    EXPECT_NE(pmd.find("| sys0 | 8 |"), std::string::npos) << pmd;
    EXPECT_NE(pmd.find("## Samplings"), std::string::npos) << pmd;
    EXPECT_NE(pmd.find("| sys0 | " + (dir / "other/sys0") + " | 4 | "), std::string::npos) << pmd;
  }
  // GENEA's numerical evaluation (eval/genea.h) beside it: a byte-for-byte copy of the real
  // files, the noisier copies, and motion whose figures are known in closed form.
  const std::string id = j["sessions"][0].get<std::string>();
  for (const char* p : {"a", "b"}) {
    std::filesystem::create_directories(dir / ("copy/" + id));
    std::filesystem::copy_file(dir / ("data/" + id + "_" + p + ".bvh"),
                               dir / ("copy/" + id + "/person_" + p + ".bvh"));
  }
  // On the dataset's skeleton (cm, 60 fps), every rotation zero, so every joint moves as the
  // root: A's root x = k f² cm (f the frame), at 30 fps (every other frame) a second difference of
  // 8k cm a frame, a constant 8k × 30² cm/s², and no jerk; B's root on a circle of R = 10 cm at 1
  // Hz across the y-z plane, whose 2nd and 3rd differences at 30 fps have the norms 4R sin²(π/30)
  // and 8R sin³(π/30) on every frame.
  const std::string real_a = test::read_text(dir / ("data/" + id + "_a.bvh"));
  const Bvh shape = read_bvh(dir / ("data/" + id + "_a.bvh"));
  const std::string hierarchy = real_a.substr(0, real_a.find("MOTION"));
  // k with ten decimals: k f² is written exactly, and no velocity falls on a bin edge.
  const double R = 10, w = 2 * M_PI, k = 0.0123456789, acc_a = 8 * k * 900;
  for (const char* p : {"a", "b"}) {
    std::string text = hierarchy + fmt::format("MOTION\nFrames: {}\nFrame Time: {:.10f}\n",
                                               shape.frames, 1.0 / 60);
    for (int f = 0; f < shape.frames; ++f) {
      const double t = f / 60.0;
      text += p[0] == 'a' ? fmt::format("{:.10f} 100 0", k * f * f)
                          : fmt::format("0 {:.10f} {:.10f}", 100 + R * std::cos(w * t),
                                        R * std::sin(w * t));
      for (int c = 3; c < shape.channel_count; ++c) text += " 0";
      text += "\n";
    }
    test::write_text(dir / ("hand/" + id + "/person_" + p + ".bvh"), text);
  }
  r = test::run_shell(test::cli() + " evaluate --genea --config " + cfg + " --generated " +
                      (dir / "copy") + " --generated " + (dir / "sys1") + " --generated " +
                      (dir / "sys2") + " --generated " + (dir / "hand") + " --out " +
                      (dir / "genea"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto g = nlohmann::json::parse(test::read_text(dir / "genea/metrics.json"))["genea"];
  ASSERT_EQ(g["systems"].size(), 5u);
  for (const auto& sys : g["systems"])
    std::printf("GENEA %s: Hellinger velocity %s, acceleration %s\n",
                sys["name"].get<std::string>().c_str(), sys["hellinger_velocity"].dump().c_str(),
                sys["hellinger_acceleration"].dump().c_str());
  EXPECT_EQ(g["parameters"]["histograms_leave_out"], nlohmann::json({"Hips"}));
  const auto& real_g = g["systems"][0];
  const auto& copy_g = g["systems"][1];
  EXPECT_EQ(copy_g["acceleration"], real_g["acceleration"]);
  EXPECT_EQ(copy_g["jerk"], real_g["jerk"]);
  EXPECT_LT(copy_g["hellinger_velocity"].get<double>(), 1e-7);
  EXPECT_LT(copy_g["hellinger_acceleration"].get<double>(), 1e-7);
  // 3° of noise, then 10° (whose accelerations all lie past GENEA's last edge of 49 cm/s²).
  for (const char* h : {"hellinger_velocity", "hellinger_acceleration"})
    EXPECT_GT(g["systems"][2][h].get<double>(), 1e-3) << h;
  EXPECT_GT(g["systems"][3]["hellinger_velocity"].get<double>(),
            g["systems"][2]["hellinger_velocity"].get<double>());
  EXPECT_TRUE(g["systems"][3]["hellinger_acceleration"].is_null());
  EXPECT_DOUBLE_EQ(g["systems"][3]["beyond_last_bin"]["acceleration"].get<double>(), 1.0);
  const double s = std::sin(M_PI / 30), acc_b = 900 * 4 * R * s * s,
               jerk_b = 27000 * 8 * R * s * s * s;
  const auto& hand = g["systems"][4];
  EXPECT_EQ(hand["sequences"], 2);
  EXPECT_NEAR(hand["acceleration"]["per_sequence"][0].get<double>(), acc_a, acc_a * 1e-6);
  EXPECT_NEAR(hand["acceleration"]["per_sequence"][1].get<double>(), acc_b, acc_b * 1e-6);
  EXPECT_NEAR(hand["jerk"]["per_sequence"][0].get<double>(), 0, 1e-6);
  EXPECT_NEAR(hand["jerk"]["per_sequence"][1].get<double>(), jerk_b, jerk_b * 1e-6);
  EXPECT_NEAR(hand["acceleration"]["mean"].get<double>(), (acc_a + acc_b) / 2, acc_b * 1e-6);
  EXPECT_NEAR(hand["acceleration"]["std"].get<double>(), std::abs(acc_a - acc_b) / 2, acc_b * 1e-6);
  // Every acceleration is past the last edge (49 cm/s²): no histogram to compare.
  EXPECT_TRUE(hand["hellinger_acceleration"].is_null());
  EXPECT_NEAR(hand["jerk"]["mean"].get<double>(), jerk_b / 2, jerk_b * 1e-6);
  EXPECT_NEAR(hand["jerk"]["std"].get<double>(), jerk_b / 2, jerk_b * 1e-6);
  // The same motion's mean joint speed (m/s, every joint moving as the root): per 30 fps frame
  // A moves k (8g + 4) cm from frame g, so over a clip starting at s of K frames its mean is
  // k (8 (s + (K - 2) / 2) + 4) × 0.3 m/s; B moves along the chord 2R sin(π/30) cm a frame.
  const auto ms = nlohmann::json::parse(test::read_text(dir / "genea/metrics.json"));
  const auto& hand_m = ms["systems"][4];
  const int K = ms["parameters"]["clip_frames"].get<int>();
  const double speed_b = 2 * R * s * 0.3;
  ASSERT_GT(hand_m["clip_ids"].size(), 0u);
  for (size_t c = 0; c < hand_m["clip_ids"].size(); ++c) {
    const std::string cid = hand_m["clip_ids"][c].get<std::string>();
    const int start = std::stoi(cid.substr(cid.rfind(':') + 1));
    const double speed_a = k * (8 * (start + (K - 2) / 2.0) + 4) * 0.3;
    EXPECT_NEAR(hand_m["speed"]["per_clip"][c].get<double>(), (speed_a + speed_b) / 2, 1e-6) << cid;
  }
  // The head's facing evaluate reads: the store's mean pose's head axis, a unit vector.
  const auto& axis = ms["parameters"]["head_axis"];
  ASSERT_EQ(axis.size(), 3u);
  EXPECT_NEAR(std::hypot(axis[0].get<double>(), axis[1].get<double>(), axis[2].get<double>()), 1.0,
              1e-9);
  // One session: its by_session speed is the mean of the same closed forms over its clips.
  double session_speed = 0;
  for (size_t c = 0; c < hand_m["clip_ids"].size(); ++c) {
    const std::string cid = hand_m["clip_ids"][c].get<std::string>();
    const int start = std::stoi(cid.substr(cid.rfind(':') + 1));
    session_speed += (k * (8 * (start + (K - 2) / 2.0) + 4) * 0.3 + speed_b) / 2;
  }
  session_speed /= hand_m["clip_ids"].size();
  const auto& by_session = hand_m["kinematics"]["by_session"];
  ASSERT_EQ(by_session.size(), 1u) << by_session.dump();
  EXPECT_NEAR(by_session[id]["speed"].get<double>(), session_speed, 1e-6);
  EXPECT_EQ(by_session[id]["person_clips"].get<size_t>(), 2 * hand_m["clip_ids"].size());
  EXPECT_NEAR(
      by_session[id]["speed_ratio_to_real"].get<double>(),
      session_speed / ms["systems"][0]["kinematics"]["by_session"][id]["speed"].get<double>(),
      1e-6);
  EXPECT_EQ(hand_m["kinematics"]["by_session_jerk_ratio_max"]["session"], id);
  const double real_speed = ms["systems"][0]["speed"]["value"].get<double>();
  EXPECT_NEAR(hand_m["speed"]["ratio_to_real"].get<double>(),
              hand_m["speed"]["value"].get<double>() / real_speed, 1e-9);
  EXPECT_NEAR(hand_m["kinematics"]["by_group"]["arms"]["speed"].get<double>(),
              hand_m["speed"]["value"].get<double>(), 1e-6);  // every joint as the root
  std::printf("GENEA hand system: acceleration %.6f (closed form %.6f), jerk %.6f (%.6f)\n",
              hand["acceleration"]["per_sequence"][1].get<double>(), acc_b,
              hand["jerk"]["per_sequence"][1].get<double>(), jerk_b);
  EXPECT_NE(test::read_text(dir / "genea/metrics.md").find("## GENEA's numerical evaluation"),
            std::string::npos);
  EXPECT_NE(test::read_text(dir / "genea/metrics.md").find("| " + id + " | hand | "),
            std::string::npos);
  // The same figures from GENEA's definitions written again in NumPy on an independent reading
  // of the files (tests/eval/genea_reference.py): the real files, the noisy copy, the hand-made.
  if (test::run_shell("/usr/bin/python3 -c 'import numpy'").exit_code == 0) {
    auto files = [&](const std::string& a, const std::string& b) { return a + "," + b; };
    const std::string real_files =
        files(dir / ("data/" + id + "_a.bvh"), dir / ("data/" + id + "_b.bvh"));
    r = test::run_shell(
        "/usr/bin/python3 " + std::string(SA_SOURCE_DIR) +
        "/tests/eval/genea_reference.py --unit-m 0.01 --skip 1 --width 0.05 real:" + real_files +
        " sys1:" +
        files(dir / ("sys1/" + id + "/person_a.bvh"), dir / ("sys1/" + id + "/person_b.bvh")) +
        " hand:" +
        files(dir / ("hand/" + id + "/person_a.bvh"), dir / ("hand/" + id + "/person_b.bvh")));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto ref = nlohmann::json::parse(r.output.substr(r.output.find('[')));
    const int mine[] = {0, 2, 4};
    for (int k = 0; k < 3; ++k) {
      const auto &a = ref[k], &b = g["systems"][mine[k]];
      for (const char* m : {"acceleration", "jerk"})
        for (const char* f : {"mean", "std"})
          EXPECT_NEAR(a[m][f].get<double>(), b[m][f].get<double>(),
                      1e-9 * std::max(1.0, std::abs(a[m][f].get<double>())))
              << a["name"] << " " << m << " " << f;
      for (const char* h : {"hellinger_velocity", "hellinger_acceleration"}) {
        EXPECT_EQ(a[h].is_null(), b[h].is_null()) << a["name"] << " " << h;
        if (!a[h].is_null())
          EXPECT_NEAR(a[h].get<double>(), b[h].get<double>(), 1e-9) << a["name"] << " " << h;
      }
    }
  } else {
    std::printf("no numpy for /usr/bin/python3: the GENEA reference comparison did not run\n");
  }
  // Units that do not name one, or do not match the folders, are one line.
  for (const char* bad : {" --length-unit furlong", " --length-unit cm --length-unit m"}) {
    r = test::run_shell(test::cli() + " evaluate --config " + cfg + " --generated " +
                        (dir / "sys0") + bad + " --out " + (dir / "r4"));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  }
}

// Photoreal records one person per scene (channel 0 of the stereo file; the partner is
// channel 1, audio only): the whole path from a Photoreal tree to a metrics table, the
// one-person metrics on the recorded person and "n/a" for the ones that need two.
TEST(Evaluate, PhotorealTreeFromManifestToMetricsWithOnePersonPerSession) {
  test::TempDir dir;
  test::make_photoreal_tree(dir / "photoreal", 4);
  auto r = test::run_shell(test::cli() + " dataset manifest --layout photoreal " +
                           (dir / "photoreal") + " --out " + (dir / "m.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Config c;
  c.data.manifest = dir / "m.yaml";
  c.data.store = dir / "store.h5";
  c.data.val_fraction = 0, c.data.test_fraction = 0.25;
  c.run.dir = dir / "run";
  c.model.hidden = 32, c.model.blocks = 1, c.model.heads = 2, c.model.ff_mult = 2;
  c.train.batch_size = 4, c.train.steps = 30, c.train.val_every = 0;
  c.infer.ddim.steps = 4, c.infer.video = false;
  c.eval.clip_frames = 60, c.eval.fgd_window = 30, c.eval.fgd_hop = 10;
  c.eval.fgd_steps = 60, c.eval.fgd_latent = 8, c.eval.bootstrap = 50;
  const std::string cfg = dir / "c.yaml";
  test::write_text(cfg, dump_config(c));
  for (const char* step : {" preprocess", " train-fgd", " train"}) {
    r = test::run_shell(test::cli() + step + " --config " + cfg);
    ASSERT_EQ(r.exit_code, 0) << step << "\n" << r.output;
  }
  r = test::run_shell(test::cli() + " generate --config " + cfg +
                      " --split test --no-agent --out " + (dir / "gen"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The test scene's two people are its two channels.
  std::vector<std::string> scenes;
  for (const auto& e : std::filesystem::directory_iterator(dir / "gen"))
    scenes.push_back(e.path().filename().string());
  ASSERT_EQ(scenes.size(), 1u) << r.output;
  auto sj =
      nlohmann::json::parse(test::read_text((dir / "gen") + "/" + scenes[0] + "/signals.json"));
  EXPECT_EQ(sj["audio"]["a"]["channel"], 0);
  EXPECT_EQ(sj["audio"]["b"]["channel"], 1);
  EXPECT_EQ(sj["audio"]["a"]["path"], sj["audio"]["b"]["path"]);
  r = test::run_shell(test::cli() + " evaluate --config " + cfg + " --generated " + (dir / "gen") +
                      " --out " + (dir / "eval"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 of 1 test sessions have one person's motion"), std::string::npos)
      << r.output;
  auto j = nlohmann::json::parse(test::read_text(dir / "eval/metrics.json"));
  ASSERT_EQ(j["systems"].size(), 3u);  // real, gen, and generate's unfiltered output
  EXPECT_EQ(j["systems"][2]["name"], "gen raw");
  for (const auto& sys : j["systems"]) {
    EXPECT_EQ(sys["clips"], 4) << sys["name"];  // 241 frames, one person: 4 clips of 60
    for (const char* m :
         {"fgd", "beat_align", "div_k", "div_kinetic", "foot_skate", "speed", "accel", "jerk"})
      EXPECT_TRUE(sys[m]["value"].is_number()) << sys["name"] << " " << m;
    for (const char* m : {"fdd", "dmss"}) {
      EXPECT_TRUE(sys[m]["value"].is_null()) << sys["name"] << " " << m;
      EXPECT_TRUE(sys[m].contains("not_applicable")) << sys["name"] << " " << m;
    }
    EXPECT_TRUE(sys["interaction"]["gaze_at_partner"]["value"].is_null());
    EXPECT_TRUE(sys["interaction"].contains("not_applicable"));
  }
  EXPECT_GT(j["systems"][0]["div_k"]["value"].get<double>(), 0.0);  // the fixture moves
  const std::string md = test::read_text(dir / "eval/metrics.md");
  std::printf("%s\n", md.substr(0, md.find("\nValues")).c_str());
  // The main table: the generated row has its FGD, n/a for FDD and DMSS, numbers after.
  const size_t row = md.find("| gen | 4 |");
  ASSERT_NE(row, std::string::npos) << md;
  const std::string line = md.substr(row, md.find('\n', row) - row);
  int bars = 0;
  std::vector<std::string> cells;
  std::string cur;
  for (char ch : line) {
    if (ch == '|') {
      if (bars++ > 0) cells.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  // system, clips, the metrics, GENEA's two Hellinger distances
  ASSERT_EQ(cells.size(), 2u + kMotionMetricCount + 2) << line;
  EXPECT_EQ(cells[4], " n/a ") << line;                           // FDD
  EXPECT_EQ(cells[5], " n/a ") << line;                           // DMSS
  EXPECT_NE(cells[2].find('['), std::string::npos) << line;       // FGD with its interval
  EXPECT_NE(cells[9].find("× real"), std::string::npos) << line;  // speed, against real
  EXPECT_NE(md.find("| gen | n/a | n/a | n/a | n/a | n/a | n/a |"), std::string::npos) << md;
}

}  // namespace
}  // namespace sa::eval
