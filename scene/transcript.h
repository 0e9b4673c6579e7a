// Word-level transcripts of the two speakers, the vocabulary the director, the generator and the
// metrics share (no LLM, no network):
//   [{"speaker": "a", "word": "hello", "start": 0.32, "end": 0.61}, ...]   (seconds)
// read from a file, or made from voice activity in the two tracks (each speech segment becomes
// one "<speech>" entry). Transcription through an endpoint is the agent's
// (agent/transcript.h).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "data/audio/audio_io.h"

namespace sa {

struct Word {
  int speaker = 0;  // 0 = a, 1 = b
  std::string word;
  double start = 0, end = 0;
};

struct Transcript {
  std::vector<Word> words;  // sorted by start
  bool from_voice_activity = false;

  // Words by start (stable: words of one start keep their order).
  void sort();
  double duration() const;
  // Words whose start lies in [t0, t1).
  std::vector<Word> between(double t0, double t1) const;
  // Seconds each speaker talks in [t0, t1).
  std::pair<double, double> talk_time(double t0, double t1) const;
};

// Reads a transcript file; throws InputError naming the file and the entry.
Transcript read_transcript(const std::string& path);
void write_transcript(const std::string& path, const Transcript& t);

// The lines of [t0, t1) as text for prompts: `A: "so I was thinking" (2.6-3.4 s)`, one line per
// run of one speaker; voice-activity transcripts read `A speaks (2.6-3.4 s)`.
std::string transcript_text(const Transcript& t, double t0, double t1);

// The start time of the first occurrence of `phrase` (case and punctuation ignored, a
// phrase as consecutive words) starting in [from_s, until_s); when the phrase is not found,
// its first word alone; nullopt when neither is.
std::optional<double> find_trigger(const Transcript& t, const std::string& phrase, double from_s,
                                   double until_s);

// Lower-case letters, digits and apostrophes of a word.
std::string normalise_word(const std::string& word);

// Speech segments of each track from short-time energy (agent/README.md: 20 ms frames,
// threshold 30 dB below the track's loud frames' level, gaps under 0.3 s merged, segments
// under 0.2 s dropped): person a's from `audio_a`, b's from `audio_b`.
Transcript voice_activity_transcript(const Audio& audio_a, const Audio& audio_b);
// The same rule on one track's 20-ms frame levels (dB; `dt` seconds a frame): its segments
// (start, end) in seconds.
std::vector<std::pair<double, double>> speech_segments_from_levels(const std::vector<double>& db,
                                                                   double dt);

}  // namespace sa
