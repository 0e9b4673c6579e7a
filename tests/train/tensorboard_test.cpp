// TensorBoard event files (train/tensorboard/): the checksum against its published check
// value, and a run's tb/ folder read back by an independent reader (tests/train/
// read_tensorboard.py: Python's protobuf and a CRC written from the format alone) holding every
// metrics.jsonl scalar with its step, value (float32) and time, and the resolved config as text.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "tests/test_utils.h"
#include "train/tensorboard/crc32c.h"
#include "train/tensorboard/event_writer.h"

namespace sa {
namespace {

TEST(Crc32c, MatchesTheCastagnoliCheckValue) {
  EXPECT_EQ(tensorboard::crc32c("123456789"), 0xE3069283u);  // the CRC catalogue's check
  EXPECT_EQ(tensorboard::crc32c(""), 0u);
  EXPECT_EQ(tensorboard::masked_crc32c(""), 0xa282ead8u);
  // 0xE3069283 rotated right by 15 bits, plus the mask's constant.
  EXPECT_EQ(tensorboard::masked_crc32c("123456789"),
            ((0xE3069283u >> 15) | (0xE3069283u << 17)) + 0xa282ead8u);
}

// The independent reader's JSON for a tb/ folder; skips without protoc or python3-protobuf.
nlohmann::json read_back(const std::string& dir) {
  const std::string reader = std::string(SA_SOURCE_DIR) + "/tests/train/read_tensorboard.py";
  const std::string proto = std::string(SA_SOURCE_DIR) + "/train/tensorboard/event.proto";
  auto r = test::run_shell("/usr/bin/python3 " + reader + " " + dir + " " + proto);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output.substr(r.output.find('{')));
}

bool have_reader() {
  return test::run_shell("protoc --version && /usr/bin/python3 -c 'import google.protobuf'")
             .exit_code == 0;
}

TEST(EventWriter, RecordsReadBackWithTheirValuesAndTimes) {
  if (!have_reader())
    SA_SKIP_WITHOUT_SETUP("no protoc or python3-protobuf (scripts/setup.sh installs them)");
  test::TempDir dir;
  const std::string tb = dir / "tb";
  std::filesystem::create_directories(tb);
  test::write_text(tb + "/events.out.tfevents.1.old", "an earlier run's log");
  {
    tensorboard::EventWriter w(tb);
    EXPECT_EQ(w.removed(), 1);
    w.scalars(10, 1700000000.25, {{"loss", 0.1}, {"lr", 1e-4}});
    w.scalars(20, 1700000001.5, {{"loss", 1.0 / 3}});
    w.text(0, 1700000000.0, "config", "    train:\n      steps: 20\n");
  }
  const nlohmann::json j = read_back(tb);
  EXPECT_EQ(j["files"], 1);
  EXPECT_EQ(j["records"], 4);  // the file version, two scalar events, the text
  EXPECT_EQ(j["file_version"], "brain.Event:2");
  EXPECT_EQ(j["scalars"]["loss"],
            nlohmann::json({{10, static_cast<double>(0.1f), 1700000000.25},
                            {20, static_cast<double>(static_cast<float>(1.0 / 3)), 1700000001.5}}));
  EXPECT_EQ(j["scalars"]["lr"][0][1].get<double>(), static_cast<double>(1e-4f));
  EXPECT_EQ(j["texts"]["config"], "    train:\n      steps: 20\n");
  EXPECT_EQ(j["plugins"]["config"], "text");
}

TEST(EventWriter, AFolderThatCannotBeMadeIsOneLine) {
  test::TempDir dir;
  test::write_text(dir / "file", "x");
  try {
    tensorboard::EventWriter w(dir / "file/tb");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("file/tb"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sa
