#include <gtest/gtest.h>

#include "infer/dyad_generator.h"

namespace sa {
namespace {

// The generator's one config: the checkpoint's model, diffusion and audio features, the user's
// everything else, the user's audio paths where given.
TEST(GenerationConfig, TrainedSettingsFromTheCheckpointTheRestAndPathsFromTheUser) {
  Config trained, user;
  trained.model.hidden = 64;
  trained.diffusion.prediction = "x0";
  trained.audio.turn_bank = true;
  trained.audio.wavlm_dir = "/training-machine/wavlm";
  trained.audio.cache_dir = "/training-machine/cache";
  trained.infer.ddim.cfg_scale = 1.0;
  user.model.hidden = 999;
  user.diffusion.prediction = "eps";
  user.audio.turn_bank = false;
  user.audio.wavlm_dir = "/mine/wavlm";
  user.infer.ddim.cfg_scale = 3.0;
  user.infer.root.mode = RootDecode::kBlend;
  user.data.mirror_pairs = {{"L", "R"}};
  Config c = generation_config(trained, user);
  EXPECT_EQ(c.model.hidden, 64);
  EXPECT_EQ(c.diffusion.prediction, "x0");
  EXPECT_TRUE(c.audio.turn_bank);  // the features the model was trained on
  EXPECT_EQ(c.audio.wavlm_dir, "/mine/wavlm");
  EXPECT_EQ(c.audio.cache_dir, "/training-machine/cache");  // not given: the checkpoint's
  EXPECT_DOUBLE_EQ(c.infer.ddim.cfg_scale, 3.0);
  EXPECT_EQ(c.infer.root.mode, RootDecode::kBlend);
  EXPECT_EQ(c.data.mirror_pairs.at("L"), "R");
}

}  // namespace
}  // namespace sa
