// Hostile input through the CLI: a cut WAV, audio and motion of different lengths, clip stores
// whose datasets disagree with their attributes (rewritten with h5py), a checkpoint trained on
// another skeleton. Each is one line on stderr, exit 2, and nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

namespace fs = std::filesystem;
const char* kPython = "/usr/bin/python3";

bool have_h5py() {
  return test::run_shell(std::string(kPython) + " -c 'import h5py'").exit_code == 0;
}

// Exit 2 and one error line, the last thing printed (log lines may come before it), naming
// each of `words`.
void expect_refused(const test::CommandResult& r, const std::vector<std::string>& words) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  std::string out = r.output;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  const std::string last =
      out.substr(out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1);
  EXPECT_EQ(last.rfind("error: ", 0), 0u) << r.output;
  int errors = 0;
  for (size_t at = 0; (at = out.find("error", at)) != std::string::npos; ++at) ++errors;
  EXPECT_EQ(errors, 1) << r.output;
  for (const auto& w : words) EXPECT_NE(last.find(w), std::string::npos) << w << ": " << r.output;
}

// Files under `dir` (recursively) outside its audio feature cache, to see that nothing was
// left behind (the cache keeps the features of the files that could be read).
int files_under(const std::string& dir) {
  if (!fs::exists(dir)) return 0;
  int n = 0;
  for (auto& e : fs::recursive_directory_iterator(dir))
    n += e.is_regular_file() && e.path().string().find("/audio_cache/") == std::string::npos;
  return n;
}

std::string config_for(const test::TempDir& dir, const std::string& name,
                       const std::string& manifest) {
  std::string path = dir / (name + ".yaml");
  test::write_text(path, "run: {dir: " + (dir / (name + "_run")) + "}\n" + "data: {manifest: " +
                             manifest + ", store: " + (dir / (name + "_store/clips.h5")) +
                             ", val_fraction: 0.0, test_fraction: 0.5}\n"
                             "model: {hidden: 32, blocks: 1, heads: 2, ff_mult: 2}\n"
                             "train: {steps: 2, batch_size: 2, val_every: 0, checkpoint_every: 2}\n"
                             "infer: {video: false}\n");
  return path;
}

// A WAV whose header declares 11 s but whose file holds 0.09 s.
TEST(HostileInput, TruncatedWavIsRefusedByAudioFeaturesAndPreprocess) {
  test::TempDir dir;
  test::write_tone_wav(dir / "long.wav", 220, 11.0, 16000);
  fs::resize_file(dir / "long.wav", 44 + 2 * 1440);  // the header and 0.09 s of 16-bit samples
  auto r = test::run_shell(test::cli() + " audio features --audio " + (dir / "long.wav") +
                           " --out " + (dir / "o.h5"));
  expect_refused(r, {"long.wav", "truncated", "11.00 s", "0.09 s"});
  EXPECT_FALSE(fs::exists(dir / "o.h5"));
  std::string manifest = test::make_generic_dataset(dir / "data", 2);
  fs::copy_file(dir / "long.wav", dir / "data/s01_a.wav", fs::copy_options::overwrite_existing);
  r = test::run_shell(test::cli() + " preprocess --config " + config_for(dir, "c", manifest));
  expect_refused(r, {"s01_a.wav", "truncated"});
  EXPECT_EQ(files_under(dir / "c_store"), 0);
}

// Audio 1.5 s shorter than its motion is refused (data.max_length_mismatch_s, 1 s); 0.5 s is
// trimmed and said.
TEST(HostileInput, AudioAndMotionLengthsFurtherApartThanTheToleranceAreRefused) {
  test::TempDir dir;
  std::string manifest = test::make_generic_dataset(dir / "data", 2);
  test::write_tone_wav(dir / "data/s00_b.wav", 330, 6.5);  // the motion lasts 8 s
  std::string cfg = config_for(dir, "c", manifest);
  auto r = test::run_shell(test::cli() + " preprocess --config " + cfg);
  // Person a is read first: their motion against the partner's (b's) audio.
  expect_refused(r, {"s00_a.bvh", "8.03 s", "the partner's audio", "s00_b.wav", "6.50 s",
                     "max_length_mismatch_s (1 s)"});
  EXPECT_EQ(files_under(dir / "c_store"), 0);
  test::write_tone_wav(dir / "data/s00_b.wav", 330, 7.5);
  r = test::run_shell(test::cli() + " preprocess --config " + cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("trimmed to 7.50 s"), std::string::npos) << r.output;
}

// Stores rewritten with h5py so that a dataset disagrees with the attributes: `train`,
// `generate --split` and `evaluate` all open stores through the same reader.
TEST(HostileInput, StoresWhoseDatasetsDisagreeWithTheirAttributesAreRefused) {
  if (!have_h5py()) SA_SKIP_WITHOUT_SETUP("python3-h5py missing: the stores cannot be rewritten");
  test::TempDir dir;
  std::string cfg = config_for(dir, "c", test::make_generic_dataset(dir / "data", 2));
  auto r = test::run_shell(test::cli() + " preprocess --config " + cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string store = dir / "c_store/clips.h5";
  const std::string good = dir / "good.h5";
  fs::copy_file(store, good);
  struct Case {
    const char* name;
    const char* python;  // run on the open file `f`
    std::vector<std::string> words;
  };
  const Case cases[] = {
      {"motion width",
       "m = f['motion'][:, :, :30]; del f['motion']; f['motion'] = m",
       {"motion is [", ", 30]", "[N, 150, 39]"}},
      {"audio width",
       "a = f['audio_self'][:, :, :50]; del f['audio_self']; f['audio_self'] = a",
       {"audio_self is [", ", 50]", "audio_dim is 82"}},
      {"split missing", "del f['split']", {"missing dataset 'split'"}},
      {"statistics width",
       "s = f['stats/motion_std'][:20]; del f['stats/motion_std']; "
       "f['stats/motion_std'] = s",
       {"stats/motion_std is [20]", "39 features"}},
      {"integer motion",
       "m = f['motion'][:].astype('int32'); del f['motion']; f['motion'] = m",
       {"motion: integer values"}},
  };
  for (const Case& c : cases) {
    fs::copy_file(good, store, fs::copy_options::overwrite_existing);
    auto py = test::run_shell(std::string(kPython) + " -c \"import h5py\nwith h5py.File('" + store +
                              "', 'r+') as f:\n    " + c.python + "\"");
    ASSERT_EQ(py.exit_code, 0) << c.name << ": " << py.output;
    r = test::run_shell(test::cli() + " train --config " + cfg);
    std::vector<std::string> words = c.words;
    words.push_back("clips.h5");
    SCOPED_TRACE(c.name);
    expect_refused(r, words);
    EXPECT_FALSE(fs::exists(dir / "c_run/checkpoints/last.pt"));
  }
}

// A checkpoint trained on the 11-joint fixture skeleton meets the 21-joint synthetic corpus's
// store: `generate --split` and `train --resume` refuse it before writing anything.
TEST(HostileInput, CheckpointFromAnotherSkeletonIsRefused) {
  test::TempDir dir;
  std::string a = config_for(dir, "a", test::make_generic_dataset(dir / "data", 2));
  for (const char* cmd : {" preprocess", " train"}) {
    auto r = test::run_shell(test::cli() + cmd + " --config " + a);
    ASSERT_EQ(r.exit_code, 0) << cmd << ": " << r.output;
  }
  auto r = test::run_shell(test::cli() + " dataset synthetic --out " + (dir / "syn") +
                           " --sessions 2 --seconds 8 --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string b = config_for(dir, "b", dir / "syn/manifest.yaml");
  r = test::run_shell(test::cli() + " preprocess --config " + b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string ckpt = dir / "a_run/checkpoints/last.pt";
  r = test::run_shell(test::cli() + " generate --config " + b + " --checkpoint " + ckpt +
                      " --split test --no-agent --out " + (dir / "gen"));
  expect_refused(r, {"last.pt", "another skeleton", "11 joints", "21 joints", "clips.h5"});
  EXPECT_FALSE(fs::exists(dir / "gen"));
  fs::create_directories(dir / "b_run/checkpoints");
  fs::copy_file(ckpt, dir / "b_run/checkpoints/last.pt");
  r = test::run_shell(test::cli() + " train --resume --config " + b);
  expect_refused(r, {"last.pt", "another skeleton"});
}

}  // namespace
}  // namespace sa
