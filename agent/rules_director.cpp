#include "agent/rules_director.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "agent/context.h"
#include "agent/mapping.h"
#include "agent/signal_parser.h"
#include "core/log.h"

namespace sa::agent {
namespace {

using Words = std::set<std::string>;

const Words kIntimate = {"love", "honey", "darling", "sweetheart", "babe", "baby", "mom", "mum",
                         "dad",  "sis",   "bro",     "dear",       "miss", "kiss", "hug"};
const Words kFriendly = {"friend", "buddy",   "mate", "dude", "hey",   "guys",    "haha",
                         "lol",    "awesome", "cool", "fun",  "party", "weekend", "hi"};
const Words kFormal = {"sir",      "madam",     "mr",       "mrs",       "ms",
                       "dr",       "professor", "meeting",  "interview", "appointment",
                       "company",  "client",    "manager",  "please",    "regards",
                       "schedule", "report",    "contract", "position"};
const Words kHostile = {"hate",  "stupid",     "shut",  "liar",    "fault", "angry",
                        "idiot", "ridiculous", "blame", "furious", "never"};
const Words kShared = {"look",   "watch", "screen", "view",    "together", "walk",
                       "window", "show",  "map",    "picture", "over"};
const Words kSeated = {"sit",       "seat",   "seated", "chair", "table", "dinner", "lunch",
                       "breakfast", "coffee", "sofa",   "couch", "desk",  "bench"};
// Affirming or emotionally salient words that invite a listener's nod.
const Words kNodWords = {"yes",        "yeah",   "right",     "exactly", "sure",       "agree",
                         "true",       "okay",   "ok",        "love",    "great",      "amazing",
                         "wonderful",  "sorry",  "sad",       "really",  "wow",        "absolutely",
                         "definitely", "thanks", "thank",     "glad",    "happy",      "excited",
                         "terrible",   "awful",  "important", "believe", "understand", "promise"};
const Words kBackchannels = {"mhm", "mm", "uh-huh", "yeah", "yes", "right", "okay", "ok", "sure"};
// Emphatic words a partner may mirror with a gesture.
const Words kEmphasis = {"this",  "so",   "big",    "huge",  "all",    "everything",
                         "whole", "like", "really", "never", "always", "tiny",
                         "far",   "high", "here",   "there"};

int count_hits(const Transcript& t, const Words& words) {
  int n = 0;
  for (const Word& w : t.words) n += words.count(normalise_word(w.word)) > 0;
  return n;
}

const Word* first_in(const std::vector<Word>& words, int speaker, const Words& list) {
  for (const Word& w : words) {
    if (w.speaker == speaker && (list.empty() || list.count(normalise_word(w.word)))) return &w;
  }
  return nullptr;
}

double wrap_deg(double d) { return std::remainder(d, 360.0); }

constexpr double kTalkGap = 0.6;    // s: one speaker's words closer than this are one stretch
constexpr double kGazeHoldS = 0.3;  // s: a listener's gaze outlasts the talk by this

// Nods at phrase ends: a speaker's word followed by at least kPauseS of their silence ends a
// phrase, when the phrase (words less than kPauseS apart) lasted kPhraseMinS; the listener nods
// kNodDelayS after it (backchannels come a few hundred milliseconds into a pause), at most one
// nod every kNodSpacingS.
constexpr double kPauseS = 0.2;
constexpr double kPhraseMinS = 0.6;
constexpr double kNodDelayS = 0.2;
constexpr double kNodSpacingS = 1.0;

struct Stretch {
  double from, to;
  std::string first_word;
};

// The stretches of `speaker`'s talk among `words` (sorted by start): words closer than `gap`.
std::vector<Stretch> talk_stretches(const std::vector<Word>& words, int speaker,
                                    double gap = kTalkGap) {
  std::vector<Stretch> out;
  for (const Word& w : words) {
    if (w.speaker != speaker) continue;
    if (!out.empty() && w.start - out.back().to < gap)
      out.back().to = std::max(out.back().to, w.end);
    else
      out.push_back({w.start, w.end, w.word});
  }
  return out;
}

struct PhraseEnd {
  int speaker;
  double end_s;
};

// The phrase ends of both speakers in `words` (sorted by start): the ends of their stretches of
// talk with pauses under kPauseS that last kPhraseMinS or more, in time order.
std::vector<PhraseEnd> phrase_ends(const std::vector<Word>& words) {
  std::vector<PhraseEnd> out;
  for (int p = 0; p < 2; ++p)
    for (const Stretch& s : talk_stretches(words, p, kPauseS))
      if (s.to - s.from >= kPhraseMinS) out.push_back({p, s.to});
  std::sort(out.begin(), out.end(),
            [](const PhraseEnd& a, const PhraseEnd& b) { return a.end_s < b.end_s; });
  return out;
}

}  // namespace

RulesDirector::RulesDirector(const Config& config) : config_(config) {}

SceneDesign RulesDirector::design_scene(const Transcript& t) {
  SceneDesign d = default_scene(config_);
  if (!config_.agent.scene_designer) return d;
  const int intimate = count_hits(t, kIntimate), friendly = count_hits(t, kFriendly),
            formal = count_hits(t, kFormal), hostile = count_hits(t, kHostile);
  const int best = std::max({intimate, friendly, formal, hostile});
  SceneContext& c = d.context;
  c.scenario =
      t.from_voice_activity ? "a conversation (no words: voice activity only)" : "a conversation";
  if (best == 0) {
    c.closeness = "neutral";
  } else if (hostile == best) {
    c.closeness = "hostile";
  } else if (intimate == best) {
    c.closeness = "intimate";
  } else if (formal == best) {
    c.closeness = "formal";
  } else {
    c.closeness = "friendly";
  }
  c.formality = c.closeness == "formal"                                    ? "formal"
                : (c.closeness == "friendly" || c.closeness == "intimate") ? "informal"
                                                                           : "neutral";
  c.relationship = c.closeness == "intimate"   ? "close partners or family"
                   : c.closeness == "friendly" ? "friends"
                   : c.closeness == "formal"   ? "professional acquaintances"
                   : c.closeness == "hostile"  ? "people in conflict"
                                               : "acquaintances";
  // Distance (Hall) and formation (Kendon) from closeness and a shared focus.
  double metres = 1.0;
  DistanceClass dc = DistanceClass::kSocial;
  if (c.closeness == "intimate") dc = DistanceClass::kInterpersonal, metres = 0.6;
  if (c.closeness == "friendly") metres = 0.85;
  if (c.closeness == "formal") metres = 1.15;
  if (c.closeness == "hostile") dc = DistanceClass::kPublic, metres = 1.4;
  Formation f = Formation::kVisAVis;
  if (c.closeness == "friendly" || c.closeness == "intimate") f = Formation::kLShaped;
  if (count_hits(t, kShared) >= 2) f = Formation::kSideBySide;
  auto [b_from_a, a_from_b] = formation_clocks(f, true);
  d.formation = formation_name(f);
  d.distance_class = distance_class_name(dc);
  d.layout = layout_from_clocks(b_from_a, a_from_b, metres);
  const bool seated = count_hits(t, kSeated) > 0;
  d.posture[0] = d.posture[1] = seated ? "sit" : "stand";
  d.record = {{"hits",
               {{"intimate", intimate},
                {"friendly", friendly},
                {"formal", formal},
                {"hostile", hostile},
                {"shared_focus", count_hits(t, kShared)},
                {"seated", count_hits(t, kSeated)}}},
              {"b_clock", clock_text(b_from_a)},
              {"a_clock", clock_text(a_from_b)}};
  log::info("scene (rules): {}, {} at {:.2f} m, {}", c.closeness, d.formation, metres,
            d.posture[0]);
  return d;
}

namespace {

// Who talks in a round and how close the two are: what the rules read.
struct RoundTalk {
  double talk[2] = {0, 0};
  int speaker = 0, listener = 1;
  std::vector<Word> words;
  std::string closeness;
  bool close = false;
};

// Gaze: a listener attends to the speaker for as long as they talk. Each stretch of the
// partner's talk in the round (words less than kTalkGap apart) gets one gaze signal, from its
// first word to its end plus a short hold, never shorter than the closeness class's duration.
// Both people: the round's listener, and the speaker during a backchannel.
void gaze_rules(const RoundView& view, const RoundTalk& rt, std::vector<Signal>& out,
                nlohmann::json& notes) {
  const char* cls = rt.close ? "long" : rt.closeness == "neutral" ? "medium" : "short";
  for (int p = 0; p < 2; ++p) {
    if (std::abs(partner_angle(view.person[p], view.person[1 - p])) > 100 * M_PI / 180) continue;
    for (auto [from, to, word] : talk_stretches(rt.words, 1 - p)) {
      out.push_back(
          {SignalType::kGaze, p, from, std::max(gaze_seconds(cls), to - from + kGazeHoldS)});
      notes.push_back({{"rule", p == rt.listener ? "listener looks at the speaker"
                                                 : "looks at the partner while they talk"},
                       {"word", word},
                       {"class", cls},
                       {"until_s", to}});
    }
  }
}

// Meshing with the word lists (agent.nod_cue words or both): a nod on the speaker's affirming
// or salient words or the listener's backchannel, one a round; without words (voice activity),
// where the speaker's segment ends.
void word_nods(const RoundView& view, const RoundTalk& rt, const Transcript& t,
               const std::string& nod_cue, std::vector<Signal>& out, nlohmann::json& notes) {
  const Word* cue = first_in(rt.words, rt.speaker, kNodWords);
  if (!cue) cue = first_in(rt.words, rt.listener, kBackchannels);
  if (cue) {
    out.push_back({SignalType::kNod, rt.listener, cue->start, kNodSeconds});
    notes.push_back({{"rule", "listener nods"}, {"word", cue->word}});
    return;
  }
  if (nod_cue != "words" || !t.from_voice_activity || !first_in(rt.words, rt.speaker, {}) ||
      rt.talk[rt.speaker] <= 1.5)
    return;
  double end = 0;
  for (const Word& w : rt.words)
    if (w.speaker == rt.speaker) end = std::max(end, w.end);
  out.push_back(
      {SignalType::kNod, rt.listener, std::min(end, view.end_s - kNodSeconds), kNodSeconds});
  notes.push_back({{"rule", "listener nods at the speaker's pause"}});
}

// Spatial: keep the formation's directions and the distance class's range. Turning toward the
// partner (a listener who turned to look at the speaker and stayed turned) narrows the
// formation and is left alone; only turning away is corrected. The listener (or A in silence)
// corrects the distance, stepping toward or away.
void spatial_rules(const SceneDesign& scene, const RoundView& view, const RoundTalk& rt,
                   std::vector<Signal>& out, nlohmann::json& notes) {
  auto formation = parse_formation(scene.formation).value_or(Formation::kVisAVis);
  auto [b_from_a, a_from_b] = formation_clocks(formation, scene.layout.theta_deg >= 0);
  const double want[2] = {clock_to_radians(b_from_a) * 180 / M_PI,
                          clock_to_radians(a_from_b) * 180 / M_PI};
  auto [lo, hi] =
      distance_range(parse_distance_class(scene.distance_class).value_or(DistanceClass::kSocial));
  const double d = distance_between(view.person[0], view.person[1]);
  for (int p = 0; p < 2; ++p) {
    double now = partner_angle(view.person[p], view.person[1 - p]) * 180 / M_PI;
    double off = wrap_deg(now - want[p]);
    Signal s{SignalType::kMove, p, view.start_s, view.end_s - view.start_s};
    bool act = false;
    const bool toward = std::abs(now) < std::abs(want[p]);
    if (std::abs(off) > 30 && !toward) s.turn_deg = std::clamp(off, -60.0, 60.0), act = true;
    const bool mover = (rt.talk[0] >= rt.talk[1] ? 1 : 0) == p;
    if (mover && (d < lo - 0.1 || d > hi + 0.1)) {
      double target = std::clamp(d, lo, hi), step = std::min(kMaxStepM, std::abs(d - target));
      double dir = (now * M_PI / 180) + (d > hi ? 0 : M_PI);
      s.forward_m = step * std::cos(dir), s.left_m = step * std::sin(dir), act = true;
    }
    if (!act) continue;
    out.push_back(s);
    notes.push_back({{"rule", "keep the formation and distance"},
                     {"person", p ? "b" : "a"},
                     {"partner_deg", now},
                     {"distance_m", d}});
  }
}

}  // namespace

std::vector<Signal> RulesDirector::direct_round(const SceneDesign& scene, const RoundView& view,
                                                const Transcript& t, nlohmann::json& record) {
  const AgentConfig& ac = config_.agent;
  if (!ac.dynamic_controller) {
    record["dynamic_controller"] = "off";
    return {};
  }
  record["context"] = describe_view(view);
  record["transcript"] = transcript_text(t, view.start_s, view.end_s);
  std::vector<Signal> out;
  nlohmann::json notes = nlohmann::json::array();
  RoundTalk rt;
  std::tie(rt.talk[0], rt.talk[1]) = t.talk_time(view.start_s, view.end_s);
  rt.words = t.between(view.start_s, view.end_s);
  rt.closeness = scene.context.closeness;
  rt.close = rt.closeness == "intimate" || rt.closeness == "friendly";
  const bool feedback = ac.gesture_predictor && rt.closeness != "hostile";
  // Meshing: nods where the partner's phrase ends (a pause invites feedback).
  if (feedback && ac.nod_cue != "words") pause_nods(view, t, out, notes);
  if (rt.talk[0] + rt.talk[1] > 0.1) {
    rt.speaker = rt.talk[0] >= rt.talk[1] ? 0 : 1;
    rt.listener = 1 - rt.speaker;
    record["speaker"] = rt.speaker ? "b" : "a";
    if (ac.gaze_predictor) gaze_rules(view, rt, out, notes);
    if (feedback && ac.nod_cue != "pause") word_nods(view, rt, t, ac.nod_cue, out, notes);
    // Matching: close partners mirror an emphatic speaker, at most every other round.
    const Word* emphatic = first_in(rt.words, rt.speaker, kEmphasis);
    if (feedback && rt.close && emphatic && view.round - last_imitation_round_ >= 2 &&
        rt.talk[rt.speaker] >= 1.5) {
      out.push_back({SignalType::kImitate, rt.listener, emphatic->start, kImitationSeconds});
      notes.push_back({{"rule", "close partner mirrors the speaker"}, {"word", emphatic->word}});
      last_imitation_round_ = view.round;
    }
  }
  if (ac.spatial_predictor) spatial_rules(scene, view, rt, out, notes);
  record["rules"] = notes;
  return out;
}

void RulesDirector::pause_nods(const RoundView& view, const Transcript& t, std::vector<Signal>& out,
                               nlohmann::json& notes) {
  for (const PhraseEnd& e : phrase_ends(t.words)) {
    const double at = e.end_s + kNodDelayS;
    if (at < view.start_s || at >= view.end_s) continue;
    const int nodder = 1 - e.speaker;
    if (!nod_times_[nodder].empty() && at - nod_times_[nodder].back() < kNodSpacingS) continue;
    out.push_back({SignalType::kNod, nodder, at, kNodSeconds});
    nod_times_[nodder].push_back(at);
    notes.push_back({{"rule", "listener nods at the partner's phrase end"},
                     {"person", nodder ? "b" : "a"},
                     {"phrase_end_s", e.end_s}});
  }
}

nlohmann::json RulesDirector::summary() const {
  return {{"backend", "rules"}, {"model", "none"}, {"prompt_variants", "n/a (rules)"}};
}

}  // namespace sa::agent
