// The live page's microphone (`socialagent stream --serve PORT --mic a|b`; app/live_mic.h has the
// server's side). LiveMic.start claims the person (one page per person), asks for the microphone,
// turns it into 16-bit mono PCM at the stream's rate (an AudioContext at that rate: the browser
// resamples the device) and sends it in messages of about 128 ms to /mic/audio, one at a time and
// in order: the next waits for the answer, and what piles up past two seconds (a stalled
// connection) is dropped here and counted. Closing the page ends the input (/mic/end, sent as a
// beacon), and the stream writes its files. `deviceId` picks the input (empty: the browser's
// default). What was sent is in state.mics[person] (and state.mic, the last one started), for a
// test.
(function () {
  'use strict';
  const PILE_S = 2;  // audio waiting to be sent beyond this is dropped

  async function start(person, spec, state, say, deviceId) {
    state.mics = state.mics || {};
    const m = (state.mic = state.mics[person] = {person, claimed: false, started: false, messages: 0, sent_bytes: 0,
                            kept_s: 0, dropped_here_bytes: 0, dropped_by_stream_s: 0, level: 0,
                            peak: 0,
                            ended: false, refused: null, ms: {}});
    // When each step was done, in ms after the start (claimed, microphone, first_kept).
    const t0 = (m.t0 = performance.now());
    const mark = (what) => { if (m.ms[what] === undefined) m.ms[what] = performance.now() - t0; };
    const refuse = (why) => {
      m.refused = why;
      say('Person ' + person.toUpperCase() + "'s microphone: " + why);
    };
    const claim = await fetch('/mic/claim?person=' + person, {method: 'POST'});
    if (claim.status !== 200) return refuse((await claim.text()).trim());
    const {token} = await claim.json();
    m.claimed = true;
    mark('claimed');
    const query = '/mic/audio?person=' + person + '&token=' + token;
    const endUrl = '/mic/end?person=' + person + '&token=' + token;
    let input;
    try {
      const audio = {channelCount: 1, echoCancellation: true, noiseSuppression: false};
      if (deviceId) audio.deviceId = {exact: deviceId};
      input = await navigator.mediaDevices.getUserMedia({audio});
    } catch (e) {
      navigator.sendBeacon(endUrl);
      return refuse('the browser gave no microphone (' + e.message + '; it needs this page on ' +
                    '127.0.0.1, localhost or https)');
    }
    mark('microphone');
    const context = new AudioContext({sampleRate: spec.rate});
    await context.resume();
    mark('audio_running');
    const source = context.createMediaStreamSource(input);
    const tap = context.createScriptProcessor(2048, 1, 1);
    const mute = context.createGain();
    mute.gain.value = 0;  // the tap must reach the output to run; nobody should hear it
    source.connect(tap);
    tap.connect(mute);
    mute.connect(context.destination);

    const pile = [];
    let piled = 0, sending = false;
    const stop = () => {
      if (m.ended) return;
      m.ended = true;
      tap.onaudioprocess = null;
      source.disconnect();
      for (const t of input.getTracks()) t.stop();
      context.close();
    };
    tap.onaudioprocess = (e) => {
      const x = e.inputBuffer.getChannelData(0);
      const pcm = new Int16Array(x.length);
      let peak = 0;
      for (let i = 0; i < x.length; ++i) {
        const v = Math.max(-1, Math.min(1, x[i]));
        pcm[i] = v < 0 ? v * 32768 : v * 32767;
        peak = Math.max(peak, Math.abs(v));
      }
      m.level = peak;
      m.peak = Math.max(m.peak, peak);
      pile.push(pcm);
      piled += pcm.length;
      while (piled > PILE_S * spec.rate) {
        const old = pile.shift();
        piled -= old.length;
        m.dropped_here_bytes += old.byteLength;
      }
      send();
    };
    // One message at a time, as much of the pile as one message holds.
    async function send() {
      if (sending || m.ended) return;
      sending = true;
      while (pile.length && !m.ended) {
        let n = 0;
        const most = Math.floor(spec.max_message_bytes / 2);
        const parts = [];
        while (pile.length && n + pile[0].length <= most) {
          const p = pile.shift();
          parts.push(p);
          n += p.length;
        }
        piled -= n;
        const body = new Int16Array(n);
        let at = 0;
        for (const p of parts) {
          body.set(p, at);
          at += p.length;
        }
        let answer;
        try {
          answer = await fetch(query, {method: 'POST', body: body.buffer,
                                       headers: {'Content-Type': 'application/octet-stream'}});
        } catch (e) {
          refuse('the stream is gone (' + e.message + ')');
          stop();
          break;
        }
        if (answer.status !== 200) {
          refuse((await answer.text()).trim());
          stop();
          break;
        }
        const j = await answer.json();
        m.messages += 1;
        m.sent_bytes += body.byteLength;
        m.started = m.started || !j.waiting;
        m.kept_s += j.kept / spec.rate;
        if (j.kept > 0) mark('first_kept');
        m.dropped_by_stream_s += (j.dropped || 0) / spec.rate;
      }
      sending = false;
    }
    window.addEventListener('pagehide', () => {
      if (!m.ended) navigator.sendBeacon(endUrl);
      stop();
    });
    return {stop, context};
  }

  window.LiveMic = {start};
})();
