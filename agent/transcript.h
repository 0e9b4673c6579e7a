// Transcripts the director obtains: from a file, from an OpenAI-compatible
// /audio/transcriptions endpoint (one request per track, word timestamps, cached by the audio's
// hash), or, with neither, from voice activity in the two tracks. The transcript itself is
// scene/'s vocabulary (scene/transcript.h).
#pragma once

#include <string>

#include "core/config.h"
#include "data/audio/audio_io.h"
#include "scene/transcript.h"

namespace sa::agent {

// Both tracks through {agent.asr_base_url}/audio/transcriptions (multipart, agent.asr_model,
// timestamp_granularities[]=word), cached under `cache_dir` by the audio's SHA-256; throws
// InputError when the endpoint fails. A track with a channel is sent as that channel alone
// (a mono WAV), so each person's words are their own.
Transcript transcribe(const AgentConfig& config, const AudioTrack& audio_a,
                      const AudioTrack& audio_b, const std::string& cache_dir);

// The conversation's transcript for the director: `path` when given; else transcription when
// agent.asr_base_url is set; else voice activity of the two tracks (logged as such).
Transcript obtain_transcript(const AgentConfig& config, const std::string& path,
                             const AudioTrack& audio_a, const AudioTrack& audio_b,
                             const std::string& cache_dir);

}  // namespace sa::agent
