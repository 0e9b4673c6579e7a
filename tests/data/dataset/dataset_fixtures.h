// Fixture dataset trees for the manifest, adapter and preprocess tests: synthetic BVH and
// tone WAVs in a generic manifest, the InterAct layout and the Photoreal layout.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "data/audio/audio_io.h"
#include "tests/data/motion/motion_fixtures.h"
#include "tests/test_utils.h"

namespace sa::test {

inline std::vector<float> tone_samples(double hz, double seconds, int rate) {
  std::vector<float> s(static_cast<size_t>(std::llround(seconds * rate)));
  for (size_t i = 0; i < s.size(); ++i) {
    double env = 0.5 + 0.5 * std::sin(2 * M_PI * 1.5 * i / rate);  // syllable-like bursts
    s[i] = static_cast<float>(0.3 * env * std::sin(2 * M_PI * hz * i / rate));
  }
  return s;
}

inline void write_tone_wav(const std::string& path, double hz, double seconds, int rate = 22050) {
  write_wav_channels(path, {tone_samples(hz, seconds, rate)}, rate);
}

// `sessions` sessions of two people, 8 s each: BVH at 60 fps, WAV at 22.05 kHz.
// Returns the manifest path.
inline std::string make_generic_dataset(const std::string& dir, int sessions) {
  std::string m = "name: fixture\nlength_unit: cm\nsessions:\n";
  for (int s = 0; s < sessions; ++s) {
    std::string id = fmt::format("s{:02}", s);
    m += fmt::format("  - id: {}\n    people:\n", id);
    for (const char* p : {"a", "b"}) {
      write_text(fmt::format("{}/{}_{}.bvh", dir, id, p), make_bvh_text("ZXY", 481, 60));
      write_tone_wav(fmt::format("{}/{}_{}.wav", dir, id, p), p[0] == 'a' ? 220 : 330, 8.0);
      m += fmt::format("      - {{bvh: {}_{}.bvh, audio: {}_{}.wav}}\n", id, p, id, p);
    }
  }
  write_text(dir + "/manifest.yaml", m);
  return dir + "/manifest.yaml";
}

// InterAct-like: ROOT/seqNN/{A,B}.bvh (position + rotation on every joint, ZYX, 60 fps),
// {A,B}.wav and {A,B}_states.csv.
inline void make_interact_tree(const std::string& root, int sequences) {
  for (int s = 0; s < sequences; ++s) {
    for (const char* p : {"A", "B"}) {
      std::string base = fmt::format("{}/seq{:02}/{}", root, s, p);
      // Position channels on every joint: rewrite the channel lines of the fixture BVH.
      std::string text = make_bvh_text("ZYX", 481, 60);
      Bvh bvh = parse_bvh(text);
      for (auto& j : bvh.joints) {
        j.channels = {BvhChannel::kXpos, BvhChannel::kYpos, BvhChannel::kZpos,
                      BvhChannel::kZrot, BvhChannel::kYrot, BvhChannel::kXrot};
      }
      Motion m = bvh_to_motion(parse_bvh(text));
      Bvh out = bvh;
      out.channel_count = 6 * static_cast<int>(out.joints.size());
      out.values.assign(static_cast<size_t>(out.frames) * out.channel_count, 0.0);
      for (size_t j = 0; j < out.joints.size(); ++j)
        out.joints[j].first_channel = 6 * static_cast<int>(j);
      for (int f = 0; f < out.frames; ++f) {
        double* v = out.values.data() + static_cast<size_t>(f) * out.channel_count;
        for (size_t j = 0; j < out.joints.size(); ++j) {
          Eigen::Vector3d p = j == 0 ? m.root_positions[f] : m.skeleton.offsets[j];
          Eigen::Vector3d e = matrix_to_euler(m.rot(f, static_cast<int>(j)).toRotationMatrix(),
                                              parse_euler_order("ZYX")) *
                              (180.0 / M_PI);
          double* jv = v + 6 * j;
          jv[0] = p.x(), jv[1] = p.y(), jv[2] = p.z(), jv[3] = e[0], jv[4] = e[1], jv[5] = e[2];
        }
      }
      write_text(base + ".bvh", format_bvh(out));
      write_tone_wav(base + ".wav", p[0] == 'A' ? 200 : 300, 8.0, 16000);
      write_text(base + "_states.csv", "frame,state\n0,stand\n240,walk\n");
    }
  }
}

// Photoreal-like: ROOT/PXB/sceneNN_audio.wav (48 kHz stereo) + sceneNN_body_pose.bvh.
inline void make_photoreal_tree(const std::string& root, int scenes) {
  for (int s = 0; s < scenes; ++s) {
    std::string base = fmt::format("{}/PXB/scene{:02}", root, s);
    write_text(base + "_body_pose.bvh", make_bvh_text("XYZ", 241, 30));
    write_wav_channels(base + "_audio.wav",
                       {tone_samples(250, 8.0, 48000), tone_samples(400, 8.0, 48000)}, 48000);
  }
  write_text(root + "/PXB/notes.txt", "not part of the dataset\n");
}

}  // namespace sa::test
