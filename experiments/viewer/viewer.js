// The report's 3D viewer (experiments/html_report.cpp inlines this after three.js r147's
// three.min.js and OrbitControls.js). Both people's motion, read from the
// <script type="application/json" id="motion-a|motion-b"> blocks (rotations per joint and
// frame, experiments/viewer_motion.h), plays in sync with the page's <video> (its mixed speech
// is the clock) or, without a video, with an internal clock. Orbit and zoom with the mouse;
// play/pause, scrub; the director's timeline gets a cursor, and clicking a signal or a word
// jumps there. window.viewerState tells a test what was drawn and how long it took.
// It starts after the page's load event, so the page shows first.
function startViewer() {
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
  if (!window.THREE || !THREE.OrbitControls) {
    fail('three.js did not load');
    return;
  }

  const renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(1);
  state.gl_ms = performance.now() - t0;
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f2);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888880, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(3, 8, 4);
  // No shadow map: its extra pass and shaders cost 0.6 s of the first frame in software GL;
  // each person's contact mark on the floor shows where they stand.
  scene.add(sun, new THREE.GridHelper(40, 80, 0xbbbbbb, 0xdddddd));

  const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 0.05, 200);
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.enableDamping = true;

  // One person's motion (experiments/viewer_motion.h: rotations already converted from the
  // BVH): bones posed by hand each frame, drawn as cylinders with a sphere on the head and a
  // contact mark under the body.
  function bytes(text) {
    const b = atob(text || ''), n = b.length, u8 = new Uint8Array(n);
    for (let i = 0; i < n; ++i) u8[i] = b.charCodeAt(i);
    return u8.buffer;
  }
  const floats = (text) => new Float32Array(bytes(text));
  const QUATERNION_SCALE = 32767;  // experiments/viewer_motion.h: int16 = round(c × 32767)
  const quaternions = (text) => Float32Array.from(new Int16Array(bytes(text)),
                                                  (v) => v / QUATERNION_SCALE);
  function person(data, colour) {
    const F = data.frames, joints = data.joints;
    const bones = joints.map((j) => {
      const bone = new THREE.Bone();
      bone.name = j.name;
      bone.position.fromArray(j.offset);
      return bone;
    });
    joints.forEach((j, i) => { if (j.parent >= 0) bones[j.parent].add(bones[i]); });
    const rotated = joints.map((j, i) => i).filter((i) => !joints[i].end);  // rotations' order
    const rotations = quaternions(data.rotations), rootPath = floats(data.root);
    const translations = floats(data.translations);
    const J = rotated.length, T = data.translated.length;
    if (rotations.length !== F * J * 4 || rootPath.length !== F * 3 ||
        translations.length !== F * T * 3)
      throw new Error('motion arrays do not match ' + F + ' frames of ' + J + ' joints');
    const root = bones[0];
    const holder = new THREE.Group();
    holder.add(root);
    holder.scale.setScalar(data.scale);
    scene.add(holder);
    const material = new THREE.MeshLambertMaterial({color: colour});
    const unit = new THREE.CylinderGeometry(1, 1, 1, 10);
    const limbs = [];
    for (const bone of bones) {
      if (!bone.parent || !bone.parent.isBone) continue;
      const mesh = new THREE.Mesh(unit, material);
      scene.add(mesh);
      limbs.push({bone, mesh});
    }
    const head = bones.find((b, i) => !joints[i].end && /head/i.test(b.name)) ||
                 bones[bones.length - 1];
    const headMark = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), material);
    scene.add(headMark);
    const contact = new THREE.Mesh(new THREE.CircleGeometry(0.28, 32),
                                   new THREE.MeshBasicMaterial({color: colour, transparent: true,
                                                                opacity: 0.25}));
    contact.rotation.x = -Math.PI / 2;
    contact.position.y = 0.002;
    scene.add(contact);
    // The pose at frame f + w (0 <= w < 1): rotations slerped, positions blended.
    const q = [0, 0, 0, 0];
    function setFrame(f, w) {
      const g = Math.min(f + 1, F - 1);
      for (let k = 0; k < J; ++k) {
        THREE.Quaternion.slerpFlat(q, 0, rotations, (f * J + k) * 4, rotations, (g * J + k) * 4, w);
        bones[rotated[k]].quaternion.fromArray(q).normalize();
      }
      const lerp = (v, a, b, out) => out.set(v[a] + w * (v[b] - v[a]),
                                             v[a + 1] + w * (v[b + 1] - v[a + 1]),
                                             v[a + 2] + w * (v[b + 2] - v[a + 2]));
      lerp(rootPath, f * 3, g * 3, root.position);
      for (let k = 0; k < T; ++k)
        lerp(translations, (f * T + k) * 3, (g * T + k) * 3,
             bones[rotated[data.translated[k]]].position);
    }
    return {bones, root, holder, limbs, head, headMark, contact, setFrame, frames: F,
            fps: data.fps, duration: F > 1 ? (F - 1) / data.fps : 0};
  }

  const up = new THREE.Vector3(0, 1, 0), a = new THREE.Vector3(), b = new THREE.Vector3();
  function pose(p, t) {
    const x = Math.max(0, Math.min(t * p.fps, p.frames - 1)), f = Math.floor(x);
    p.setFrame(f, x - f);
    p.holder.updateMatrixWorld(true);
    const thick = 0.035;  // metres, in the scene's frame
    for (const {bone, mesh} of p.limbs) {
      bone.getWorldPosition(a);
      bone.parent.getWorldPosition(b);
      const length = a.distanceTo(b);
      mesh.visible = length > 1e-6;
      if (!mesh.visible) continue;
      mesh.position.copy(a).add(b).multiplyScalar(0.5);
      mesh.quaternion.setFromUnitVectors(up, b.sub(a).normalize());
      mesh.scale.set(thick, length, thick);
    }
    p.head.getWorldPosition(a);
    p.headMark.position.copy(a);
    p.headMark.scale.setScalar(0.11);
    p.root.getWorldPosition(b);
    p.contact.position.set(b.x, 0.002, b.z);
  }

  let people;
  try {
    people = ['motion-a', 'motion-b'].map((id, i) => {
      const block = document.getElementById(id);
      if (!block) throw new Error('no ' + id + ' block');
      return person(JSON.parse(block.textContent), COLOURS[i]);
    });
  } catch (e) {
    fail(String(e.message || e));
    return;
  }
  state.parse_ms = performance.now() - t0;
  // The camera: three-quarters, perpendicular to the line between the two, framing both.
  pose(people[0], 0);
  pose(people[1], 0);
  const pa = people[0].root.getWorldPosition(new THREE.Vector3());
  const pb = people[1].root.getWorldPosition(new THREE.Vector3());
  const mid = pa.clone().add(pb).multiplyScalar(0.5);
  const across = pb.clone().sub(pa).setY(0);
  const span = Math.max(across.length(), 0.5);
  across.normalize();
  const side = new THREE.Vector3(-across.z, 0, across.x);
  const distance = Math.max(3.8, 1.9 * span + 1.8);
  camera.position.copy(mid).addScaledVector(side, distance * 0.8)
      .addScaledVector(across, distance * 0.35).setY(1.9 + 0.25 * span);
  controls.target.set(mid.x, 0.7, mid.z);
  controls.update();

  const duration = Math.min(people[0].duration, people[1].duration);
  window.viewer = {THREE, scene, camera, controls, people};  // for the console and tests
  const video = document.querySelector('video');
  const play = document.getElementById('viewer-play');
  const scrub = document.getElementById('viewer-scrub');
  const clock = document.getElementById('viewer-time');
  const cursor = document.getElementById('timeline-cursor');
  const px = cursor ? Number(cursor.dataset.px) : 0, x0 = cursor ? Number(cursor.dataset.x0) : 0;
  scrub.max = String(duration);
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
    for (const p of people) pose(p, t);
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
      Object.assign(state, {ready: true, people: people.length,
                            first_frame_ms: performance.now() - t0,
                            frames: Math.min(people[0].frames, people[1].frames), duration});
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
