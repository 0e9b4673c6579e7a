// The live page's microphone (app/live_mic.h) through the stream's server on 127.0.0.1, no model:
// the audio a page sends reaches the stream's buffer sample for sample, and every hostile client
// (a second page for the same person, a foreign origin, a wrong token, a malformed or oversized
// message, audio faster than real time, a full buffer) gets a clear refusal while the first page
// goes on.
#include "app/live_mic.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/live_server.h"
#include "data/audio/audio_io.h"
#include "data/audio/live_audio.h"
#include "tests/test_utils.h"

namespace sa::app {
namespace {

// `n` samples of a ramp as 16-bit little-endian PCM, the first one `from`.
std::string pcm(int n, int from = 0) {
  std::string bytes(2 * static_cast<size_t>(n), '\0');
  for (int i = 0; i < n; ++i) {
    const int16_t v = static_cast<int16_t>((from + i) % 20000 - 10000);
    bytes[2 * i] = static_cast<char>(v & 0xff);
    bytes[2 * i + 1] = static_cast<char>((v >> 8) & 0xff);
  }
  return bytes;
}

// A page of the stream: claims a person, sends audio, ends.
struct Page {
  httplib::Client c;
  std::string person, token;
  httplib::Headers origin;
  Page(int port, std::string who, std::string from = "")
      : c("127.0.0.1", port), person(std::move(who)) {
    if (!from.empty()) origin = {{"Origin", from}};
    c.set_read_timeout(5, 0);
  }
  httplib::Result claim() {
    auto r = c.Post(("/mic/claim?person=" + person).c_str(), origin, "", "text/plain");
    if (r && r->status == 200) token = nlohmann::json::parse(r->body)["token"];
    return r;
  }
  httplib::Result send(const std::string& bytes) {
    return c.Post(("/mic/audio?person=" + person + "&token=" + token).c_str(), origin, bytes,
                  "application/octet-stream");
  }
  httplib::Result end() {
    return c.Post(("/mic/end?person=" + person + "&token=" + token).c_str(), origin, "",
                  "text/plain");
  }
};

struct Rig {
  MicInputs mic;
  LiveServer server;
  explicit Rig(std::vector<int> people, MicOptions o = {})
      : mic(std::move(people), o), server(0, "{}", options(&mic)) {}
  static LiveServerOptions options(MicInputs* m) {
    LiveServerOptions o;
    o.mic = m;
    return o;
  }
  std::string own() const { return "http://127.0.0.1:" + std::to_string(server.port()); }
};

TEST(LiveMic, ThePagesAudioReachesTheStreamSampleForSample) {
  Rig rig({0});
  Page page(rig.server.port(), "a", rig.own());
  auto claimed = page.claim();
  ASSERT_TRUE(claimed);
  ASSERT_EQ(claimed->status, 200) << claimed->body;
  EXPECT_EQ(nlohmann::json::parse(claimed->body)["rate"], 16000);
  EXPECT_TRUE(rig.mic.all_claimed());
  EXPECT_FALSE(rig.mic.all_sending());  // claimed, nothing sent yet
  // Before the conversation starts: answered, not kept.
  auto early = page.send(pcm(1600));
  ASSERT_TRUE(early);
  EXPECT_EQ(early->status, 200);
  EXPECT_EQ(nlohmann::json::parse(early->body)["waiting"], true);
  EXPECT_TRUE(rig.mic.all_sending());

  LiveAudio audio(16000);
  test::TempDir dir;
  rig.mic.start(&audio, dir.path());
  for (int m = 0; m < 5; ++m) {
    auto r = page.send(pcm(1600, 1600 * m));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(nlohmann::json::parse(r->body)["kept"], 1600);
  }
  audio.end(1);  // person b's track: silence
  ASSERT_EQ(audio.held(), 8000);
  const Audio got = audio.segment(0, 0, 8000);
  for (int i = 0; i < 8000; i += 997)
    EXPECT_FLOAT_EQ(got.samples[i], static_cast<float>(i % 20000 - 10000) / 32768.0f) << i;
  EXPECT_TRUE(rig.mic.over().empty());
  // Closing the page ends the input: the track ends and the stream is told why.
  auto ended = page.end();
  ASSERT_TRUE(ended);
  EXPECT_EQ(ended->status, 200);
  EXPECT_TRUE(audio.ended());
  EXPECT_NE(rig.mic.over().find("person a's page closed"), std::string::npos);
  rig.mic.detach();
  // What the stream kept, saved beside the run: the same samples.
  EXPECT_EQ(rig.mic.save_recordings(), std::vector<std::string>{dir / "mic_a.wav"});
  const Audio saved = read_audio(dir / "mic_a.wav");
  ASSERT_EQ(saved.samples.size(), 8000u);
  double squares = 0;
  for (int i = 0; i < 8000; ++i) {
    ASSERT_EQ(saved.samples[i], got.samples[i]) << i;
    squares += double(got.samples[i]) * got.samples[i];
  }
  EXPECT_FALSE(std::filesystem::exists(dir / ".mic_a.pcm.part"));
  const nlohmann::json s = rig.mic.stats()["a"];
  EXPECT_NEAR(s["level_dbfs"].get<double>(), 10 * std::log10(squares / 8000), 1e-6);
  EXPECT_DOUBLE_EQ(s["kept_s"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s["before_start_s"].get<double>(), 0.1);
  EXPECT_EQ(s["messages"], 6);
  EXPECT_EQ(s["ended_by_page"], true);
}

TEST(LiveMic, HostileClientsAreRefusedAndTheStreamGoesOn) {
  Rig rig({0});
  LiveAudio audio(16000);
  Page page(rig.server.port(), "a", rig.own());
  ASSERT_EQ(page.claim()->status, 200);
  rig.mic.start(&audio);
  // A second page for the same person.
  Page second(rig.server.port(), "a", rig.own());
  auto r = second.claim();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
  EXPECT_NE(r->body.find("taken by another page"), std::string::npos) << r->body;
  second.token = "0123";  // guessing
  EXPECT_EQ(second.send(pcm(160))->status, 403);
  // Another site's page, with the right token even.
  Page foreign(rig.server.port(), "a", "http://evil.example");
  foreign.token = page.token;
  r = foreign.send(pcm(160));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->body.find("http://evil.example"), std::string::npos) << r->body;
  EXPECT_EQ(foreign.end()->status, 403);
  // Malformed: an odd byte count; a person who is not a microphone's, or not a person at all.
  r = page.send(std::string(3, 'x'));
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("odd count"), std::string::npos) << r->body;
  EXPECT_EQ(Page(rig.server.port(), "b").claim()->status, 404);
  EXPECT_EQ(Page(rig.server.port(), "../etc").claim()->status, 400);
  // Oversized: over the message bound (64 KiB), refused before it is read whole.
  r = page.send(pcm(40000));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  // After all of it the page's own audio still goes in.
  Page again(rig.server.port(), "a", rig.own());
  again.token = page.token;
  r = again.send(pcm(1600));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(nlohmann::json::parse(r->body)["kept"], 1600);
  EXPECT_TRUE(rig.mic.over().empty());
  rig.mic.detach();
  // The refusals the microphone saw: the second claim, the guessed token, the odd count (the
  // foreign origin and the size are refused by the server before they reach it).
  EXPECT_EQ(rig.mic.stats()["a"]["refused_requests"], 3);
}

TEST(LiveMic, AudioFasterThanRealTimeIsDroppedAndCounted) {
  MicOptions o;
  o.slack_s = 0.5;
  Rig rig({1}, o);
  LiveAudio audio(16000);
  Page page(rig.server.port(), "b");  // a tool without an Origin, as curl
  ASSERT_EQ(page.claim()->status, 200);
  const auto t0 = std::chrono::steady_clock::now();
  rig.mic.start(&audio);
  int64_t kept = 0;
  for (int m = 0; m < 10; ++m) {  // ten seconds of audio, as fast as it goes
    auto r = page.send(pcm(16000));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    kept += nlohmann::json::parse(r->body)["kept"].get<int64_t>();
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rig.mic.detach();
  // What was kept is the slack and the time that passed, no more; the rest was counted.
  EXPECT_GE(kept, 8000);
  EXPECT_LE(kept, static_cast<int64_t>((0.5 + elapsed) * 16000) + 1);
  const nlohmann::json s = rig.mic.stats()["b"];
  EXPECT_DOUBLE_EQ(s["kept_s"].get<double>(), kept / 16000.0);
  EXPECT_NEAR(s["dropped_ahead_of_real_time_s"].get<double>(), 10.0 - kept / 16000.0, 1e-9);
  audio.end(0);
  EXPECT_EQ(audio.held(), kept);  // the buffer holds what was kept, nothing more
}

TEST(LiveMic, AFullBufferDropsAndCountsInsteadOfGrowing) {
  MicOptions o;
  o.slack_s = 100;  // only the buffer bounds it here
  Rig rig({0}, o);
  LiveAudio audio(16000, 0.5);  // half a second ahead of what the rounds let go of
  Page page(rig.server.port(), "a");
  ASSERT_EQ(page.claim()->status, 200);
  rig.mic.start(&audio);
  for (int m = 0; m < 4; ++m) ASSERT_EQ(page.send(pcm(8000))->status, 200);
  rig.mic.detach();
  const nlohmann::json s = rig.mic.stats()["a"];
  EXPECT_DOUBLE_EQ(s["kept_s"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s["dropped_buffer_full_s"].get<double>(), 1.5);
}

TEST(LiveMic, APageThatGoesSilentEndsTheInputAndOneThatLeavesEarlyGivesThePersonBack) {
  MicOptions o;
  o.idle_s = 0.2;
  Rig rig({0, 1}, o);
  Page a(rig.server.port(), "a"), b(rig.server.port(), "b");
  ASSERT_EQ(a.claim()->status, 200);
  EXPECT_FALSE(rig.mic.all_claimed());  // b's page is not there yet
  // A page that leaves before the start gives its person back to the next page.
  ASSERT_EQ(a.end()->status, 200);
  Page a2(rig.server.port(), "a");
  ASSERT_EQ(a2.claim()->status, 200);
  ASSERT_EQ(b.claim()->status, 200);
  EXPECT_TRUE(rig.mic.all_claimed());
  EXPECT_FALSE(rig.mic.all_sending());  // claimed, nothing sent yet
  LiveAudio audio(16000);
  rig.mic.start(&audio);
  EXPECT_TRUE(rig.mic.over().empty());
  for (int i = 0; i < 8; ++i) {  // a sends, b does not
    ASSERT_EQ(a2.send(pcm(800))->status, 200);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_NE(rig.mic.over().find("person b's page sent no audio for 0.2 s"), std::string::npos)
      << rig.mic.over();
  rig.mic.detach();
}

TEST(LiveMic, WhenOnePageEndsTheInputTheOthersAudioIsRefused) {
  Rig rig({0, 1});
  Page a(rig.server.port(), "a"), b(rig.server.port(), "b");
  ASSERT_EQ(a.claim()->status, 200);
  ASSERT_EQ(b.claim()->status, 200);
  LiveAudio audio(16000);
  rig.mic.start(&audio);
  ASSERT_EQ(a.send(pcm(800))->status, 200);
  ASSERT_EQ(b.send(pcm(800))->status, 200);
  ASSERT_EQ(a.end()->status, 200);
  auto r = b.send(pcm(800));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
  EXPECT_NE(r->body.find("person a's page closed its microphone"), std::string::npos) << r->body;
  EXPECT_EQ(a.send(pcm(800))->status, 409);  // its own input has ended
  rig.mic.detach();
  const nlohmann::json s = rig.mic.stats();
  EXPECT_DOUBLE_EQ(s["b"]["kept_s"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(s["b"]["before_start_s"].get<double>(), 0.0);
}

// Sixteen pages watching hold sixteen of the server's threads: a seventeenth is refused (503),
// and a microphone's requests still find a thread.
TEST(LiveMic, WatchersAreBoundedAndTheMicrophoneStillGetsThrough) {
  Rig rig({0});
  std::vector<std::thread> watchers;
  for (int i = 0; i < 16; ++i)
    watchers.emplace_back([&] {
      httplib::Client w("127.0.0.1", rig.server.port());
      w.set_read_timeout(10, 0);
      w.Get("/events", [](const char*, size_t) { return true; });
    });
  for (int i = 0; i < 300 && rig.server.clients() < 16; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(rig.server.clients(), 16);
  httplib::Client late("127.0.0.1", rig.server.port());
  auto r = late.Get("/events");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_NE(r->body.find("16 pages watch"), std::string::npos) << r->body;
  Page page(rig.server.port(), "a");
  auto claimed = page.claim();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->status, 200);
  rig.server.finish();
  for (auto& w : watchers) w.join();
}

}  // namespace
}  // namespace sa::app
