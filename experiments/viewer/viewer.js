// The report's 3D viewer (experiments/html_report.cpp inlines this after three.js r147's
// three.min.js, BVHLoader.js and OrbitControls.js). Both people's BVH, read from the
// <script type="text/plain" id="bvh-a|bvh-b"> blocks, play in sync with the page's <video>
// (its mixed speech is the clock) or, without a video, with an internal clock. Orbit and zoom
// with the mouse; play/pause, scrub; the director's timeline gets a cursor, and clicking a
// signal or a word jumps there. window.viewerState tells a test what was drawn.
// It starts after the page's load event, so the page shows before the BVH are parsed.
function startViewer() {
  'use strict';
  const COLOURS = [0xe4572e, 0x2e86de];  // person A, person B (the video's colours)
  const canvas = document.getElementById('view3d');
  const status = document.getElementById('viewer-status');
  const state = (window.viewerState = {ready: false, people: 0, frames: 0, error: null});

  function fail(message) {
    state.error = message;
    if (status) status.textContent = 'The viewer cannot show this run: ' + message;
  }
  if (!window.THREE || !THREE.BVHLoader || !THREE.OrbitControls) {
    fail('three.js did not load');
    return;
  }

  const renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(1);
  renderer.shadowMap.enabled = true;
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f2);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888880, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(3, 8, 4);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024);
  Object.assign(sun.shadow.camera, {left: -6, right: 6, top: 6, bottom: -6, near: 0.5, far: 30});
  scene.add(sun, sun.target);
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(40, 40),
                               new THREE.ShadowMaterial({opacity: 0.22}));
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  scene.add(floor, new THREE.GridHelper(40, 80, 0xbbbbbb, 0xdddddd));

  const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 0.05, 200);
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.enableDamping = true;

  // One person: the BVH's bones (animated by a mixer), drawn as capsule-like cylinders with a
  // sphere on the head and a contact mark under the body.
  function person(text, colour) {
    const bvh = new THREE.BVHLoader().parse(text);
    // three.js adds a joint's position channels to its OFFSET; Blender, MotionBuilder and this
    // project read them as replacing it (README "Your own data"): take the offset back out.
    const positioned = new Set();  // the joints whose CHANNELS include positions
    let joint = null;
    for (const line of text.slice(0, text.indexOf('MOTION')).split('\n')) {
      const w = line.trim().split(/\s+/);
      if (w[0] === 'ROOT' || w[0] === 'JOINT') joint = w.slice(1).join(' ');
      else if (w[0] === 'CHANNELS' && /position/.test(line)) positioned.add(joint);
    }
    for (const track of bvh.clip.tracks) {
      const m = /^\.bones\[(.+)\]\.position$/.exec(track.name);
      const bone = m && positioned.has(m[1]) && bvh.skeleton.getBoneByName(m[1]);
      if (!bone) continue;
      const v = track.values;
      for (let i = 0; i + 2 < v.length; i += 3) {
        v[i] -= bone.position.x, v[i + 1] -= bone.position.y, v[i + 2] -= bone.position.z;
      }
    }
    const root = bvh.skeleton.bones[0];
    const holder = new THREE.Group();
    holder.add(root);
    holder.skeleton = bvh.skeleton;  // the clip's tracks bind to ".bones[name]" through it
    scene.add(holder);
    const mixer = new THREE.AnimationMixer(holder);
    mixer.clipAction(bvh.clip).play();
    const material = new THREE.MeshLambertMaterial({color: colour});
    const unit = new THREE.CylinderGeometry(1, 1, 1, 10);
    const limbs = [];
    for (const bone of bvh.skeleton.bones) {
      if (!bone.parent || !bone.parent.isBone) continue;
      const mesh = new THREE.Mesh(unit, material);
      mesh.castShadow = true;
      scene.add(mesh);
      limbs.push({bone, mesh});
    }
    const head = bvh.skeleton.bones.find((b) => /head/i.test(b.name)) ||
                 bvh.skeleton.bones[bvh.skeleton.bones.length - 1];
    const headMark = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), material);
    headMark.castShadow = true;
    scene.add(headMark);
    const contact = new THREE.Mesh(new THREE.CircleGeometry(0.28, 32),
                                   new THREE.MeshBasicMaterial({color: colour, transparent: true,
                                                                opacity: 0.25}));
    contact.rotation.x = -Math.PI / 2;
    contact.position.y = 0.002;
    scene.add(contact);
    return {bvh, root, holder, mixer, limbs, head, headMark, contact,
            duration: bvh.clip.duration, frames: bvh.clip.tracks.length
                                                   ? bvh.clip.tracks[0].times.length : 0};
  }

  const up = new THREE.Vector3(0, 1, 0), a = new THREE.Vector3(), b = new THREE.Vector3();
  function pose(p, t) {
    p.mixer.setTime(Math.min(t, Math.max(0, p.duration - 1e-4)));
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
    people = ['bvh-a', 'bvh-b'].map((id, i) => {
      const block = document.getElementById(id);
      if (!block) throw new Error('no ' + id + ' block');
      return person(block.textContent, COLOURS[i]);
    });
  } catch (e) {
    fail(String(e.message || e));
    return;
  }
  // Lengths in centimetres (a standing body over 10 units tall) are shown in metres.
  for (const p of people) {
    p.mixer.setTime(0);
    p.holder.updateMatrixWorld(true);
    let top = -Infinity;
    for (const bone of p.bvh.skeleton.bones) top = Math.max(top, bone.getWorldPosition(a).y);
    if (top > 10) p.holder.scale.setScalar(0.01);
  }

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
                            frames: Math.min(people[0].frames, people[1].frames), duration});
      document.body.dataset.viewer = 'ready';
    }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
}
if (document.readyState === 'complete') startViewer();
else window.addEventListener('load', () => setTimeout(startViewer, 0));
