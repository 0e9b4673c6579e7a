// The live page of `socialagent stream --serve PORT` (experiments/live_page.cpp inlines this
// after three.js r147 and people.js): it reads the stream's Server-Sent Events at /events (a
// "header" event with the skeleton, one "frame" event per frame line, "end" when the stream has
// written its files) and plays both people a fixed delay behind the newest frame, so the motion
// runs smoothly between rounds. window.liveState tells a test what arrived and what was drawn.
(function () {
  'use strict';
  const COLOURS = [0xe4572e, 0x2e86de];  // person A, person B (the report's colours)
  const DELAY_S = 0.3;  // how far behind the newest frame the playhead runs
  const state = (window.liveState = {connected: false, ready: false, frames: 0, last_frame: -1,
                                     drawn: 0, shown_time: 0, ended: false, error: null});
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
    for (const p of people) p.remove();
    people = [0, 1].map((i) => P.draw(P.fromLive(h.skeleton), scene, COLOURS[i]));
    window.live = {THREE, scene, camera, controls, people, header: h};
    state.ready = true;
  });
  source.addEventListener('frame', (e) => {
    const f = JSON.parse(e.data);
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
    state.end = JSON.parse(e.data);
    source.close();
    say('The stream ended: ' + state.frames + ' frames (' + (state.frames / fps).toFixed(1) +
        ' s); its files are in the stream\'s --out folder.');
  });

  function frame() {
    const now = performance.now();
    const newest = people.length && people[0].frames ? (people[0].frames - 1) / fps : 0;
    // Real-time pace, never past the newest frame, never further behind than the delay allows.
    playhead = Math.min(newest, Math.max(playhead + (now - last) / 1000, newest - DELAY_S));
    last = now;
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
      if (!state.ended)
        say('Live: ' + state.frames + ' frames, showing ' + playhead.toFixed(2) + ' s' +
            (state.latency_s !== undefined ? ', latency ' + state.latency_s.toFixed(2) + ' s' : ''));
    }
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
})();
