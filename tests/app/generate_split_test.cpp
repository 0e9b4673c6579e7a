// `generate --split test` without a director, or with one whose Scene Designer is off: the two
// people stand as the session's own people stood at its first frame (infer.data_layout), checked
// against the synthetic corpus's own record of where it put them (<session>_events.json), and the
// configured layout when switched off.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <set>

#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

namespace fs = std::filesystem;

double wrap_deg(double a) { return std::remainder(a, 360.0); }

// The layout (theta, phi, distance) from the corpus's record: positions (x, z) and yaw about +Y
// from +Z, in the generator's top view (u, v) = (x, -z), a facing (cos alpha, sin alpha).
struct Expected {
  double theta_deg, phi_deg, distance_m;
};
Expected expected_layout(const nlohmann::json& people) {
  double u[2], v[2], alpha[2];
  for (int p = 0; p < 2; ++p) {
    const auto& q = people[p ? "b" : "a"];
    const double yaw = q["yaw_deg"].get<double>() * M_PI / 180;
    u[p] = q["x"].get<double>();
    v[p] = -q["z"].get<double>();
    alpha[p] = std::atan2(-std::cos(yaw), std::sin(yaw));  // forward (sin yaw, cos yaw) in x, z
  }
  const double theta = std::atan2(v[1] - v[0], u[1] - u[0]) - alpha[0];
  return {wrap_deg(theta * 180 / M_PI), wrap_deg((alpha[0] + theta + M_PI - alpha[1]) * 180 / M_PI),
          std::hypot(u[1] - u[0], v[1] - v[0])};
}

TEST(GenerateSplit, WithoutADirectorThePeopleStandAsTheSessionsPeopleStood) {
  test::TempDir dir;
  auto r = test::run_shell(test::cli() + " dataset synthetic --out " + (dir / "syn") +
                           " --sessions 4 --seconds 8 --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string cfg = dir / "c.yaml";
  test::write_text(cfg, "run: {dir: " + (dir / "run") + "}\ndata: {manifest: " +
                            (dir / "syn/manifest.yaml") + ", store: " + (dir / "clips.h5") +
                            ", val_fraction: 0.0, test_fraction: 0.5}\n"
                            "model: {hidden: 32, blocks: 1, heads: 2, ff_mult: 2, "
                            "partner_condition: true}\n"
                            "train: {steps: 2, batch_size: 2, val_every: 0, checkpoint_every: 2}\n"
                            "infer: {video: false, ddim_steps: 2}\n");
  for (const char* step : {" preprocess", " train"}) {
    r = test::run_shell(test::cli() + step + " --config " + cfg);
    ASSERT_EQ(r.exit_code, 0) << step << "\n" << r.output;
  }
  r = test::run_shell(test::cli() + " generate --config " + cfg +
                      " --split test --no-agent --out " + (dir / "gen"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int sessions = 0;
  std::set<long> thetas;
  for (const auto& e : fs::directory_iterator(dir / "gen")) {
    const std::string id = e.path().filename().string();
    const auto layout =
        nlohmann::json::parse(test::read_text(e.path().string() + "/signals.json"))["layout"];
    const auto record =
        nlohmann::json::parse(test::read_text((dir / "syn/") + id + "_events.json"));
    const Expected want = expected_layout(record["people"]);
    EXPECT_NEAR(wrap_deg(layout["theta_deg"].get<double>() - want.theta_deg), 0, 2.0) << id;
    EXPECT_NEAR(wrap_deg(layout["phi_deg"].get<double>() - want.phi_deg), 0, 2.0) << id;
    EXPECT_NEAR(layout["distance_m"].get<double>(), want.distance_m, 0.03) << id;
    EXPECT_NE(r.output.find("session " + id + ": placed as its people stood"), std::string::npos)
        << r.output;
    thetas.insert(std::lround(want.theta_deg));
    ++sessions;
  }
  EXPECT_EQ(sessions, 2);
  EXPECT_EQ(thetas.size(), 2u);  // two formations: the check is not one layout twice
  // A director without its Scene Designer: the same placements (the rules' formation would be
  // its own), directed there.
  r = test::run_shell(test::cli() + " generate --config " + cfg +
                      " --split test --set agent.scene_designer=false --out " + (dir / "nsd"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& e : fs::directory_iterator(dir / "nsd")) {
    const std::string id = e.path().filename().string();
    const auto sj = nlohmann::json::parse(test::read_text(e.path().string() + "/signals.json"));
    const auto record =
        nlohmann::json::parse(test::read_text((dir / "syn/") + id + "_events.json"));
    const Expected want = expected_layout(record["people"]);
    EXPECT_NEAR(wrap_deg(sj["layout"]["theta_deg"].get<double>() - want.theta_deg), 0, 2.0) << id;
    EXPECT_NEAR(wrap_deg(sj["layout"]["phi_deg"].get<double>() - want.phi_deg), 0, 2.0) << id;
    EXPECT_NEAR(sj["layout"]["distance_m"].get<double>(), want.distance_m, 0.03) << id;
    EXPECT_EQ(sj["agent"]["backend"], "rules") << id;  // directed, not the generator alone
    // The formation the Dynamic Controller keeps is the one the corpus placed them in, not the
    // default vis-a-vis.
    EXPECT_EQ(sj["scene"]["formation"], record["formation"]) << id;
    EXPECT_NE(r.output.find("session " + id + ": placed as its people stood"), std::string::npos)
        << r.output;
  }
  // Switched off: the configured layout (infer.theta_deg, phi_deg, distance).
  r = test::run_shell(test::cli() + " generate --config " + cfg +
                      " --split test --no-agent --set infer.data_layout=false --set "
                      "infer.theta_deg=30 --out " +
                      (dir / "off"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("placed as its people stood"), std::string::npos) << r.output;
  for (const auto& e : fs::directory_iterator(dir / "off")) {
    const auto layout =
        nlohmann::json::parse(test::read_text(e.path().string() + "/signals.json"))["layout"];
    EXPECT_DOUBLE_EQ(layout["theta_deg"].get<double>(), 30);
    EXPECT_DOUBLE_EQ(layout["phi_deg"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(layout["distance_m"].get<double>(), 1.0);
  }
  // --glb and --retarget: both people as one glTF scene, and each on a Talking With Hands rig.
  test::write_text(dir / "twh.bvh", test::make_twh_like_bvh_text(2, 120));
  r = test::run_shell(test::cli() + " generate --config " + cfg +
                      " --split test --no-agent --glb --retarget " + (dir / "twh.bvh") + " --out " +
                      (dir / "char"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& e : fs::directory_iterator(dir / "char")) {
    EXPECT_EQ(test::read_text(e.path().string() + "/conversation.glb").substr(0, 4), "glTF");
    for (const char* p : {"a", "b"}) {
      const std::string on_twh = e.path().string() + "/person_" + p + ".twh.bvh";
      ASSERT_TRUE(fs::exists(on_twh)) << on_twh;
      EXPECT_NE(test::read_text(on_twh).find("JOINT b_l_forearm"), std::string::npos);
    }
  }
  // A target without a humanoid (a three-joint chain) fails before anything is generated.
  test::write_text(dir / "chain.bvh",
                   "HIERARCHY\nROOT a\n{\n\tOFFSET 0 1 0\n\tCHANNELS 3 Zrotation Xrotation "
                   "Yrotation\n\tJOINT b\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Zrotation "
                   "Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}"
                   "\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.0333333\n0 0 0 0 0 0\n");
  r = test::run_shell(test::cli() + " generate --config " + cfg +
                      " --split test --no-agent --retarget " + (dir / "chain.bvh") + " --out " +
                      (dir / "none"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("chain.bvh: no humanoid found"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "none"));
}

}  // namespace
}  // namespace sa
