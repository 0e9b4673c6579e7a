// The report's 3D viewer (experiments/html_report.cpp inlines this after three.js r147's
// three.min.js, OrbitControls.js and GLTFLoader.js, and people.js). The people come from the
// page's <script type="application/json" id="motion-a|motion-b"> blocks (rotations per joint
// and frame, experiments/viewer_motion.h) or, when the report was made with `--glb`, from its
// <script type="application/octet-stream" id="motion-glb"> block (a .glb, base64); "open a
// .glb" shows any glTF file `socialagent export` wrote instead. They play in sync with the
// page's <video> (its mixed speech is the clock) or, without a video, with an internal clock.
// Orbit and zoom with the mouse; play/pause, scrub, gaze rays on/off; the director's timeline
// gets a cursor, and clicking a signal or a word jumps there. window.viewerState tells a test
// what was drawn, from which source and how long it took.
// It starts after the page's load event, so the page shows first.
async function startViewer() {
  'use strict';
  const COLOURS = [0xe4572e, 0x2e86de];  // person A, person B (the video's colours)
  const canvas = document.getElementById('view3d');
  const status = document.getElementById('viewer-status');
  const state = (window.viewerState = {ready: false, people: 0, frames: 0, error: null});
  const t0 = performance.now();  // the viewer's own times (ms): parse_ms, first_frame_ms
  state.start_ms = t0;  // since the page's navigation began

  function fail(message) {
    state.error = message;
    if (window.loadVideo) window.loadVideo();
    if (status) status.textContent = 'The viewer cannot show this run: ' + message;
  }
  if (!window.THREE || !THREE.OrbitControls || !window.ViewerPeople) {
    fail('three.js did not load');
    return;
  }

  const {renderer, scene, camera, controls} = window.ViewerPeople.stage(canvas);
  state.gl_ms = performance.now() - t0;

  // The people (experiments/viewer/people.js): from the report's .glb block when it has one,
  // else from its inline motion blocks; "open a .glb" replaces them with a file's.
  const P = window.ViewerPeople;
  let people = [];
  function show(list, source) {
    for (const p of people) p.remove();
    people = list.map((p, i) => P.draw(p, scene, COLOURS[i % COLOURS.length]));
    for (const p of people) p.showGaze(!gazeBox || gazeBox.checked);
    state.source = source;
    // The camera: three-quarters, perpendicular to the line between the first and the last
    // person, framing all.
    for (const p of people) p.pose(0);
    const first = people[0].root.getWorldPosition(new THREE.Vector3());
    const last = people[people.length - 1].root.getWorldPosition(new THREE.Vector3());
    const mid = new THREE.Vector3();
    for (const p of people) mid.add(p.root.getWorldPosition(new THREE.Vector3()));
    mid.multiplyScalar(1 / people.length);
    const across = last.clone().sub(first).setY(0);
    const span = Math.max(across.length(), 0.5);
    if (across.lengthSq() < 1e-12) across.set(1, 0, 0);
    across.normalize();
    const side = new THREE.Vector3(-across.z, 0, across.x);
    const distance = Math.max(3.8, 1.9 * span + 1.8);
    camera.position.copy(mid).addScaledVector(side, distance * 0.8)
        .addScaledVector(across, distance * 0.35).setY(1.9 + 0.25 * span);
    controls.target.set(mid.x, 0.7, mid.z);
    controls.update();
    duration = Math.min(...people.map((p) => p.duration));
    scrub.max = String(duration);
    state.people = people.length;
    state.frames = Math.min(...people.map((p) => p.frames));
    state.duration = duration;
    if (window.viewer) window.viewer.people = people;
  }
  const gazeBox = document.getElementById('viewer-gaze');
  if (gazeBox)
    gazeBox.addEventListener('change', () => people.forEach((p) => p.showGaze(gazeBox.checked)));
  const scrub = document.getElementById('viewer-scrub');
  let duration = 0;

  const glbBlock = document.getElementById('motion-glb');
  try {
    if (glbBlock) {
      show(P.fromGltf(await P.parseGltf(P.bytes(glbBlock.textContent.trim()))),
           'glb:' + (glbBlock.dataset.name || ''));
    } else {
      show(['motion-a', 'motion-b'].map((id) => {
        const block = document.getElementById(id);
        if (!block) throw new Error('no ' + id + ' block');
        return P.fromInline(JSON.parse(block.textContent));
      }), 'inline');
    }
  } catch (e) {
    fail(String(e.message || e));
    return;
  }
  state.parse_ms = performance.now() - t0;
  const picker = document.getElementById('viewer-glb');
  if (picker) {
    picker.addEventListener('change', async () => {
      const file = picker.files[0];
      if (!file) return;
      state.loading = file.name;
      try {
        show(P.fromGltf(await P.parseGltf(await file.arrayBuffer())), 'file:' + file.name);
        state.file_error = null;
        if (status) status.textContent = 'Showing ' + file.name + ' (' + people.length +
                                         (people.length === 1 ? ' person).' : ' people).');
      } catch (e) {
        state.file_error = file.name + ': ' + (e.message || e);
        if (status) status.textContent = 'Cannot show ' + state.file_error;
      }
      state.loading = null;
    });
  }

  window.viewer = {THREE, scene, camera, controls, people};  // for the console and tests
  const video = document.querySelector('video');
  const play = document.getElementById('viewer-play');
  const clock = document.getElementById('viewer-time');
  const cursor = document.getElementById('timeline-cursor');
  const px = cursor ? Number(cursor.dataset.px) : 0, x0 = cursor ? Number(cursor.dataset.x0) : 0;
  let own = {t: 0, playing: false, last: 0};
  const now = () => (video ? video.currentTime : own.t);
  function seek(t) {
    t = Math.max(0, Math.min(duration, t));
    if (video) video.currentTime = t;
    else own.t = t;
  }
  function toggle() {
    if (video) {
      if (video.paused) video.play(); else video.pause();
    } else {
      own.playing = !own.playing;
      own.last = performance.now();
    }
  }
  play.addEventListener('click', toggle);
  scrub.addEventListener('input', () => seek(Number(scrub.value)));
  for (const el of document.querySelectorAll('[data-t]'))
    el.addEventListener('click', () => seek(Number(el.dataset.t)));

  function frame() {
    if (!video && own.playing) {
      const n = performance.now();
      own.t += (n - own.last) / 1000;
      own.last = n;
      if (own.t >= duration) own.t = 0;
    }
    const t = now();
    for (const p of people) p.pose(t);
    controls.update();
    renderer.render(scene, camera);
    scrub.value = String(t);
    const playing = video ? !video.paused : own.playing;
    play.textContent = playing ? 'pause' : 'play';
    clock.textContent = t.toFixed(2) + ' / ' + duration.toFixed(2) + ' s';
    if (cursor) {
      const x = x0 + t * px;
      cursor.setAttribute('x1', x);
      cursor.setAttribute('x2', x);
    }
    if (!state.ready) {
      Object.assign(state, {ready: true, first_frame_ms: performance.now() - t0});
      document.body.dataset.viewer = 'ready';
      // The video loads once the viewer has drawn: loading both at once put the first frame
      // 0.2-0.5 s later in headless Chromium here (2.3-2.9 s instead of 2.1-2.4 s).
      if (window.loadVideo) window.loadVideo();
    }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
}
if (document.readyState === 'complete') startViewer();
else window.addEventListener('load', () => setTimeout(startViewer, 0));
