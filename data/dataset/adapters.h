// Dataset adapters: scan a released dataset's folder and write a manifest
// (data/dataset/manifest.h). File-name patterns are configurable because releases differ; a pattern
// is a path relative to the root with placeholders in braces.
#pragma once

#include <string>
#include <vector>

#include "data/dataset/manifest.h"

namespace sa {

struct AdapterOptions {
  std::string layout;  // photoreal | interact | genea
  std::string root;
  std::string length_unit = "cm";
  // Photoreal (audio2photoreal): {speaker}/{scene}; 48 kHz stereo audio, channel 0 the
  // recorded person, channel 1 the partner; the body converted to BVH beside it.
  std::string photoreal_audio = "{speaker}/{scene}_audio.wav";
  std::string photoreal_bvh = "{speaker}/{scene}_body_pose.bvh";
  std::vector<std::string> speakers;  // only these speakers (empty: all)
  // InterAct: per sequence {seq}, one BVH, WAV and state annotation per person {person}.
  std::string interact_bvh = "{seq}/{person}.bvh";
  std::string interact_audio = "{seq}/{person}.wav";
  std::string interact_states = "{seq}/{person}_states.csv";
  std::vector<std::string> interact_people = {"A", "B"};
  // GENEA 2023 (Talking With Hands): ROOT/{split}/{role}/{bvh,wav,tsv}/ with files
  // {split}_2023_v0_{id}_{role}.{ext}; the TSV transcripts are start<TAB>end<TAB>word (s).
  // One session per conversation ({split}_{id}): the main agent first, the interlocutor second.
  std::string genea_bvh = "{split}/{role}/bvh/{split}_2023_v0_{id}_{role}.bvh";
  std::string genea_audio = "{split}/{role}/wav/{split}_2023_v0_{id}_{role}.wav";
  std::string genea_tsv = "{split}/{role}/tsv/{split}_2023_v0_{id}_{role}.tsv";
  std::vector<std::string> genea_roles = {"main-agent", "interloctr"};
  bool keep_splits = false;    // the release's trn/val/tst as the sessions' train/val/test
  std::string transcript_dir;  // genea, beat2, seamless: where the transcripts (JSON) are written
  // BEAT2: one person per take {take}: the SMPL-X npz, the speech, the Praat TextGrid whose
  // IntervalTier "words" is the transcript.
  std::string beat2_motion = "smplxflame_30/{take}.npz";
  std::string beat2_audio = "wave16k/{take}.wav";
  std::string beat2_textgrid = "textgrid/{take}.TextGrid";
  // Seamless Interaction: one npz, WAV and transcript JSON per participant, at any depth under
  // the root; the two participants of an interaction share {interaction}.
  std::string seamless_motion = "{vendor}_{session}_{interaction}_{participant}.npz";
  std::string seamless_audio = "{vendor}_{session}_{interaction}_{participant}.wav";
  std::string seamless_transcript = "{vendor}_{session}_{interaction}_{participant}.json";
};

// A Praat TextGrid's IntervalTier named `tier` (long or short text format): its non-empty
// intervals as words (start s, end s, text). InputError naming the file when there is no such
// tier (and the tiers there are) or a value is not a number.
struct TextGridWord {
  double start = 0, end = 0;
  std::string word;
};
std::vector<TextGridWord> read_textgrid_words(const std::string& path,
                                              const std::string& tier = "words");

// A GENEA TSV transcript's words: (start s, end s, word). InputError naming file:line.
struct TsvWord {
  double start = 0, end = 0;
  std::string word;
};
std::vector<TsvWord> read_tsv_words(const std::string& path);

// Throws InputError when the root is missing or nothing matches the patterns.
Manifest build_manifest(const AdapterOptions& options);

// Every file under `root` whose relative path matches `pattern`; each match's placeholder
// values in the order they appear in the pattern. `choices[name]` restricts a placeholder.
struct PatternMatch {
  std::string path;
  std::vector<std::string> values;
};
std::vector<PatternMatch> match_pattern(
    const std::string& root, const std::string& pattern,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& choices = {});

}  // namespace sa
