// The live page of `socialagent stream --serve PORT` (experiments/live_page.cpp inlines this
// after three.js r147 and people.js): it reads the stream's Server-Sent Events at /events (a
// "header" event with the skeleton, one "frame" event per frame line, "end" when the stream has
// written its files, "round" with each round's director signals) and plays both people behind
// the newest frame by the longest recent wait between two rounds' frames and a margin (the hop,
// 0.7 s, at first), so the motion runs on between rounds rather than stopping at each (the time
// it stood waiting is state.stalled_s); the signals in force
// at the shown frame are named under the view (who looks at whom, a nod). A stream started with
// --mic offers its person's microphone (live_mic.js): a button per person, started at once when
// the address says ?mic=a and the browser lets it. window.liveState tells a test what arrived and
// what was drawn.
(function () {
  'use strict';
  const COLOURS = [0xe4572e, 0x2e86de];  // person A, person B (the report's colours)
  const MARGIN_S = 0.25;  // the playhead's delay beyond the longest recent wait for a round
  const GAPS = 8;         // the rounds that wait is the longest of
  const state = (window.liveState = {connected: false, ready: false, frames: 0, last_frame: -1,
                                     drawn: 0, shown_time: 0, ended: false, error: null,
                                     signals: 0, rounds: 0, active: [], delay_s: 0,
                                     stalled_s: 0});
  const status = document.getElementById('live-status');
  const say = (text) => { if (status) status.textContent = text; };
  if (!window.THREE || !THREE.OrbitControls || !window.ViewerPeople) {
    state.error = 'three.js did not load';
    say('The live view cannot start: ' + state.error);
    return;
  }
  const P = window.ViewerPeople;
  const {renderer, scene, camera, controls} = P.stage(document.getElementById('view3d'));
  camera.position.set(0.8, 2.1, 4.4);
  controls.target.set(0.8, 0.8, 0);
  controls.update();

  let people = [], fps = 30, playhead = 0, last = performance.now(), framed = false;
  // Drawn at the motion's own rate (or when the camera moves), not the display's: the browser
  // often shares the stream's cores, and a frame drawn twice is work the rounds wait for.
  let drawnAt = -1, cameraMoved = true;
  let delay = 0.7 + MARGIN_S, batchAt = 0;
  const gaps = [];
  const micControls = [];
  controls.addEventListener('change', () => { cameraMoved = true; });
  const signals = [];
  const signalsLine = document.getElementById('live-signals');
  const micBox = document.getElementById('live-mic');
  const NAMES = {gaze: (p, o) => p + ' looks at ' + o, nod: (p) => p + ' nods',
                 move: (p) => p + ' moves', imitate: (p, o) => p + ' mirrors ' + o};
  const source = new EventSource('/events');
  source.onopen = () => { state.connected = true; say('Connected; waiting for the first frame.'); };
  source.onerror = () => {
    if (state.ended) return;
    state.error = 'the stream closed';
    say('The stream closed (' + state.frames + ' frames received).');
  };
  source.addEventListener('header', (e) => {
    const h = JSON.parse(e.data).stream;
    fps = h.fps;
    delay = h.hop_s + MARGIN_S;
    for (const p of people) p.remove();
    people = [0, 1].map((i) => P.draw(P.fromLive(h.skeleton), scene, COLOURS[i]));
    window.live = {THREE, scene, camera, controls, people, header: h};
    state.ready = true;
    if (h.mic && micBox && window.LiveMic && !micBox.dataset.offered) offerMic(h.mic);
  });
  source.addEventListener('round', (e) => {
    const r = JSON.parse(e.data);
    state.rounds += 1;
    for (const s of r.signals || []) {
      signals.push(s);
      state.signals += 1;
    }
  });
  source.addEventListener('frame', (e) => {
    const f = JSON.parse(e.data);
    const arrived = performance.now();
    if (state.first_frame_ms === undefined) state.first_frame_ms = arrived;
    // A round's frames come together: the wait since the last round's sets the delay.
    if (batchAt && arrived - batchAt > 100) {
      gaps.push((arrived - batchAt) / 1000);
      if (gaps.length > GAPS) gaps.shift();
      delay = Math.max(...gaps) + MARGIN_S;
    }
    batchAt = arrived;
    if (!people.length) return;
    // A page that joins late starts at the frame it first receives; after that, every frame
    // in order.
    if (state.first_frame === undefined) state.first_frame = f.frame;
    if (f.frame !== state.first_frame + people[0].frames) {
      state.error = 'frame ' + f.frame + ' arrived after ' +
                    (state.first_frame + people[0].frames - 1);
      return;
    }
    people[0].push(f.a);
    people[1].push(f.b);
    state.frames = people[0].frames;
    state.last_frame = f.frame;
    state.latency_s = f.latency_s;
  });
  source.addEventListener('end', (e) => {
    state.ended = true;
    for (const m of micControls) m.stop();  // the stream has written its files: microphones off
    state.end = JSON.parse(e.data);
    source.close();
    say('The stream ended: ' + state.frames + ' frames (' + (state.frames / fps).toFixed(1) +
        ' s); its files are in the stream\'s --out folder.');
  });

  // Per microphone person a button and the input it records from (one page can speak for both
  // people through two inputs: a headset and a second microphone); ?mic=a starts A's at once
  // where the browser allows it.
  function offerMic(mic) {
    micBox.dataset.offered = '1';
    const wanted = new URLSearchParams(location.search).get('mic');
    const lines = {};
    mic.people.forEach((person, i) => {
      const row = document.createElement('div');
      const b = document.createElement('button');
      b.id = 'mic-' + person;
      b.textContent = 'Speak as person ' + person.toUpperCase();
      const device = document.createElement('select');
      device.id = 'mic-device-' + person;
      const line = (lines[person] = document.createElement('span'));
      const say = (text) => { line.textContent = ' ' + text; };
      // The inputs the browser lists; each person a different one at first where there are more.
      navigator.mediaDevices.enumerateDevices().then((all) => {
        const inputs = all.filter((d) => d.kind === 'audioinput');
        inputs.forEach((d, k) => {
          const o = document.createElement('option');
          o.value = d.deviceId;
          o.textContent = d.label || 'microphone ' + (k + 1);
          device.appendChild(o);
        });
        if (inputs.length > i) device.selectedIndex = i;
      });
      b.onclick = async () => {
        b.disabled = device.disabled = true;
        say('Asking for the microphone.');
        const m = await window.LiveMic.start(person, mic, state, say, device.value);
        if (!m) return;
        micControls.push(m);
        const mine = state.mics[person];
        const show = () => {
          if (mine.ended) return;
          say('Person ' + person.toUpperCase() + ' speaks through ' +
              (device.selectedOptions[0] ? device.selectedOptions[0].textContent : 'the microphone') +
              ': ' + (mine.started ? mine.kept_s.toFixed(1) + ' s sent' : 'waiting for the others') +
              ', level ' + '|'.repeat(Math.round(10 * mine.level)));
          setTimeout(show, 250);
        };
        show();
      };
      row.append(b, ' ', device, line);
      micBox.appendChild(row);
    });
    if (wanted && mic.people.includes(wanted)) document.getElementById('mic-' + wanted).click();
  }

  // The signals in force at time t (a move, which has no length, for a second from its start).
  function activeSignals(t) {
    const on = [];
    for (const s of signals) {
      const length = s.type === 'move' ? 1 : s.duration_s || 0;
      if (s.start_s <= t && t < s.start_s + length) {
        const p = s.person.toUpperCase(), o = s.person === 'a' ? 'B' : 'A';
        const text = (NAMES[s.type] || ((x) => x + ': ' + s.type))(p, o);
        if (!on.includes(text)) on.push(text);
      }
    }
    return on;
  }

  function frame() {
    const now = performance.now();
    const newest = people.length && people[0].frames ? (people[0].frames - 1) / fps : 0;
    // Real-time pace, never past the newest frame, never further behind than the delay allows.
    const ahead = playhead + (now - last) / 1000;
    if (ahead > newest && people.length && people[0].frames && !state.ended)
      state.stalled_s += Math.min(ahead - newest, (now - last) / 1000);
    playhead = Math.min(newest, Math.max(ahead, newest - delay));
    state.delay_s = delay;
    last = now;
    controls.update();
    if (!cameraMoved && Math.abs(playhead - drawnAt) < 1 / fps) {
      requestAnimationFrame(frame);
      return;
    }
    cameraMoved = false;
    drawnAt = playhead;
    if (people.length && people[0].frames) {
      for (const p of people) p.pose(playhead);
      if (!framed) {  // the camera: once, on both people's first positions
        const mid = new THREE.Vector3();
        for (const p of people) mid.add(p.root.getWorldPosition(new THREE.Vector3()));
        mid.multiplyScalar(0.5);
        controls.target.set(mid.x, 0.8, mid.z);
        camera.position.set(mid.x + 0.6, 2.1, mid.z + 4.4);
        framed = true;
      }
      state.drawn += 1;
      state.shown_time = playhead;
      state.active = activeSignals(playhead);
      if (signalsLine)
        signalsLine.textContent = 'Director: ' + (state.active.length ? state.active.join(', ') :
                                                  'no signal now') +
                                  ' (' + state.signals + ' so far)';
      if (!state.ended)
        say('Live: ' + state.frames + ' frames, showing ' + playhead.toFixed(2) + ' s' +
            (state.latency_s !== undefined ? ', latency ' + state.latency_s.toFixed(2) + ' s' : ''));
    }
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
})();
