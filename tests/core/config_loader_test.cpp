#include <gtest/gtest.h>

#include "core/config.h"
#include "core/errors.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

using test::TempDir;
using test::write_text;

// The message of the ConfigError/InputError that `fn` throws ("" when none).
template <typename Fn>
std::string error_of(Fn fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigLoader, DefaultsWhenFileIsEmpty) {
  TempDir dir;
  write_text(dir / "empty.yaml", "");
  Config c = load_config(dir / "empty.yaml");
  EXPECT_EQ(c.train.lr, 1e-4);
  EXPECT_EQ(c.data.clip_frames, 150);
  EXPECT_EQ(c.data.fps, 30);
  EXPECT_EQ(c.runtime.device, "auto");
  EXPECT_EQ(run_dir(c), "runs/default");
}

TEST(ConfigLoader, ReadsTypedValues) {
  TempDir dir;
  write_text(dir / "a.yaml",
             "run: {name: exp1}\n"
             "runtime: {threads: 2, device: cpu, seed: 7}\n"
             "data: {mirror: no, stride_frames: 15, mirror_pairs: {Lhand: Rhand}}\n"
             "train: {lr: 2.5e-4, batch_size: 8}\n");
  Config c = load_config(dir / "a.yaml");
  EXPECT_EQ(c.run.name, "exp1");
  EXPECT_EQ(run_dir(c), "runs/exp1");
  EXPECT_EQ(c.runtime.threads, 2);
  EXPECT_EQ(c.runtime.device, "cpu");
  EXPECT_EQ(c.runtime.seed, 7);
  EXPECT_FALSE(c.data.mirror);
  EXPECT_EQ(c.data.stride_frames, 15);
  EXPECT_EQ(c.data.mirror_pairs.at("Lhand"), "Rhand");
  EXPECT_DOUBLE_EQ(c.train.lr, 2.5e-4);
  EXPECT_EQ(c.train.batch_size, 8);
}

TEST(ConfigLoader, BaseInheritanceMergesDeeplyAndChildWins) {
  TempDir dir;
  write_text(dir / "base.yaml", "train: {lr: 3e-4, batch_size: 16}\ndata: {fps: 25}\n");
  write_text(dir / "sub/child.yaml", "base: ../base.yaml\ntrain: {batch_size: 4}\n");
  Config c = load_config(dir / "sub/child.yaml");
  EXPECT_DOUBLE_EQ(c.train.lr, 3e-4);  // from the base
  EXPECT_EQ(c.train.batch_size, 4);    // the child overrides
  EXPECT_EQ(c.data.fps, 25);
}

TEST(ConfigLoader, SeveralBasesApplyInOrder) {
  TempDir dir;
  write_text(dir / "one.yaml", "train: {lr: 1e-3, steps: 10}\n");
  write_text(dir / "two.yaml", "train: {lr: 2e-3}\n");
  write_text(dir / "c.yaml", "base: [one.yaml, two.yaml]\n");
  Config c = load_config(dir / "c.yaml");
  EXPECT_DOUBLE_EQ(c.train.lr, 2e-3);
  EXPECT_EQ(c.train.steps, 10);
}

TEST(ConfigLoader, OverridesWinOverFilesAndCreateSections) {
  TempDir dir;
  write_text(dir / "c.yaml", "train: {lr: 1e-3}\n");
  Config c = load_config(dir / "c.yaml", {"train.lr=2e-4", "runtime.seed=42", "run.name=x"});
  EXPECT_DOUBLE_EQ(c.train.lr, 2e-4);
  EXPECT_EQ(c.runtime.seed, 42);
  EXPECT_EQ(c.run.name, "x");
}

TEST(ConfigLoader, UnknownKeyNamesThePathAndSuggests) {
  TempDir dir;
  write_text(dir / "c.yaml", "train: {lrr: 1e-3}\n");
  std::string msg = error_of([&] { load_config(dir / "c.yaml"); });
  EXPECT_NE(msg.find("train.lrr: unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'train.lr'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("c.yaml"), std::string::npos) << msg;
}

TEST(ConfigLoader, UnknownSectionAndOverrideKeyFail) {
  TempDir dir;
  write_text(dir / "c.yaml", "trian: {lr: 1e-3}\n");
  EXPECT_NE(error_of([&] { load_config(dir / "c.yaml"); }).find("trian: unknown key"),
            std::string::npos);
  write_text(dir / "ok.yaml", "");
  EXPECT_NE(error_of([&] {
              load_config(dir / "ok.yaml", {"train.nope=1"});
            }).find("train.nope: unknown key"),
            std::string::npos);
}

TEST(ConfigLoader, WrongTypesNameKeyAndValue) {
  TempDir dir;
  write_text(dir / "c.yaml", "train: {lr: fast}\n");
  EXPECT_NE(error_of([&] {
              load_config(dir / "c.yaml");
            }).find("train.lr: expected a number, got 'fast'"),
            std::string::npos);
  write_text(dir / "d.yaml", "train: {batch_size: 1.5}\n");
  EXPECT_NE(error_of([&] {
              load_config(dir / "d.yaml");
            }).find("train.batch_size: expected an integer, got '1.5'"),
            std::string::npos);
  write_text(dir / "e.yaml", "data: {mirror: maybe}\n");
  EXPECT_NE(error_of([&] {
              load_config(dir / "e.yaml");
            }).find("data.mirror: expected true or false, got 'maybe'"),
            std::string::npos);
  write_text(dir / "f.yaml", "train: [1, 2]\n");
  EXPECT_NE(error_of([&] { load_config(dir / "f.yaml"); }).find("train: expected a mapping"),
            std::string::npos);
}

TEST(ConfigLoader, OutOfRangeAndChoices) {
  TempDir dir;
  write_text(dir / "c.yaml", "");
  EXPECT_NE(error_of([&] {
              load_config(dir / "c.yaml", {"train.lr=-1"});
            }).find("train.lr: must be > 0, got -1"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load_config(dir / "c.yaml", {"runtime.device=tpu"});
            }).find("runtime.device: expected one of auto|cpu|cuda, got 'tpu'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load_config(dir / "c.yaml", {"data.val_fraction=0.9"});
            }).find("data.val_fraction: must be in [0, 0.5], got 0.9"),
            std::string::npos);
}

TEST(ConfigLoader, RulesAcrossKeys) {
  TempDir dir;
  write_text(dir / "c.yaml", "model: {hidden: 100, heads: 8}\n");
  EXPECT_NE(error_of([&] {
              load_config(dir / "c.yaml");
            }).find("model.heads: 8 does not divide model.hidden 100"),
            std::string::npos);
  write_text(dir / "d.yaml", "model: {max_frames: 100}\n");
  EXPECT_NE(error_of([&] {
              load_config(dir / "d.yaml");
            }).find("model.max_frames: 100 is below data.clip_frames 150"),
            std::string::npos);
  // A live round must leave a known prefix in the 150-frame window (5 s at 30 fps).
  write_text(dir / "e.yaml", "stream: {hop_s: 5}\n");
  EXPECT_NE(error_of([&] {
              load_config(dir / "e.yaml");
            }).find("stream.hop_s: 5 s is not shorter than the model's window"),
            std::string::npos);
  write_text(dir / "f.yaml", "stream: {hop_s: 0.5, max_hop_s: 4.9}\n");
  EXPECT_EQ(load_config(dir / "f.yaml").stream.max_hop_s, 4.9);
  // The window in seconds, not whole seconds: 150 frames at 60 fps are 2.5 s.
  write_text(dir / "g.yaml", "data: {fps: 60}\nstream: {hop_s: 0.5, max_hop_s: 2.2}\n");
  EXPECT_EQ(load_config(dir / "g.yaml").stream.max_hop_s, 2.2);
  write_text(dir / "h.yaml", "data: {fps: 60}\nstream: {hop_s: 0.5, max_hop_s: 2.6}\n");
  EXPECT_NE(error_of([&] { load_config(dir / "h.yaml"); })
                .find("stream.max_hop_s: 2.6 s is not shorter than the model's window "
                      "(data.clip_frames / data.fps = 2.5 s)"),
            std::string::npos);
}

TEST(ConfigLoader, MissingFileSyntaxErrorAndCycle) {
  TempDir dir;
  EXPECT_NE(error_of([&] { load_config(dir / "nope.yaml"); }).find("nope.yaml: no such config"),
            std::string::npos);
  write_text(dir / "bad.yaml", "train: {lr: 1\n");
  std::string msg = error_of([&] { load_config(dir / "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  write_text(dir / "x.yaml", "base: y.yaml\n");
  write_text(dir / "y.yaml", "base: x.yaml\n");
  EXPECT_NE(error_of([&] { load_config(dir / "x.yaml"); }).find("cycle"), std::string::npos);
  write_text(dir / "m.yaml", "base: missing_base.yaml\n");
  EXPECT_NE(error_of([&] { load_config(dir / "m.yaml"); }).find("missing_base.yaml"),
            std::string::npos);
}

TEST(ConfigLoader, MalformedOverride) {
  TempDir dir;
  write_text(dir / "c.yaml", "");
  EXPECT_NE(error_of([&] { load_config(dir / "c.yaml", {"train.lr"}); }).find("key.path=value"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_config(dir / "c.yaml", {"train..lr=1"}); }).find("empty key"),
            std::string::npos);
  write_text(dir / "lr.yaml", "train: {lr: 1e-3}\n");
  EXPECT_NE(error_of([&] {
              load_config(dir / "lr.yaml", {"train.lr.x=1"});
            }).find("'lr' is not a section"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load_config(dir / "c.yaml", {"train.lr.x=1"});
            }).find("train.lr: expected a number, got a mapping"),
            std::string::npos);
}

TEST(ConfigLoader, DumpReloadsToTheSameConfig) {
  TempDir dir;
  write_text(dir / "c.yaml",
             "run: {name: r}\ntrain: {lr: 0.000123}\ndata: {mirror_pairs: {a: b}}\n");
  Config c = load_config(dir / "c.yaml");
  write_text(dir / "dumped.yaml", dump_config(c));
  Config back = load_config(dir / "dumped.yaml");
  EXPECT_EQ(dump_config(back), dump_config(c));
  EXPECT_DOUBLE_EQ(back.train.lr, 0.000123);
  EXPECT_EQ(back.data.mirror_pairs.at("a"), "b");
}

}  // namespace
}  // namespace sa
