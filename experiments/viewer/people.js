// The people the report's 3D viewer draws (experiments/viewer/viewer.js), from either source:
//   - the report's inline motion blocks (experiments/viewer_motion.h: rotations per joint and
//     frame, converted from the BVH in C++),
//   - the frame lines `socialagent stream --serve` sends (experiments/viewer/live.js), or
//   - a glTF 2.0 scene (.glb) as `socialagent export` and `generate --glb` write it, read with
//     three.js's GLTFLoader: every top node of the scene a person, its animation's tracks
//     sampled with three.js's own interpolants (rotations slerped, positions blended).
// Each person is drawn the same way: bones as cylinders, the head a sphere with a nose pointing
// where the head faces, a gaze ray on the floor's plane, a contact mark under the body.
// Classic script: defines window.ViewerPeople, read by viewer.js and live.js.
(function () {
  'use strict';

  function bytes(text) {
    const b = atob(text || ''), n = b.length, u8 = new Uint8Array(n);
    for (let i = 0; i < n; ++i) u8[i] = b.charCodeAt(i);
    return u8.buffer;
  }
  const floats = (text) => new Float32Array(bytes(text));
  const QUATERNION_SCALE = 32767;  // experiments/viewer_motion.h: int16 = round(c × 32767)
  const quaternions = (text) => Float32Array.from(new Int16Array(bytes(text)),
                                                  (v) => v / QUATERNION_SCALE);

  // The bones of a viewer skeleton (experiments/viewer_motion.h: joints with End Sites,
  // "scale"), the rotated joints' order and the group that holds them.
  function skeleton(data) {
    const joints = data.joints;
    const bones = joints.map((j) => {
      const bone = new THREE.Bone();
      bone.name = j.name;
      bone.position.fromArray(j.offset);
      return bone;
    });
    joints.forEach((j, i) => { if (j.parent >= 0) bones[j.parent].add(bones[i]); });
    const rotated = joints.map((j, i) => i).filter((i) => !joints[i].end);  // rotations' order
    const holder = new THREE.Group();
    holder.add(bones[0]);
    holder.scale.setScalar(data.scale);
    const head = data.head !== undefined ? bones[data.head] : findHead(bones);
    return {bones, rotated, root: bones[0], holder, head};
  }

  // The pose at frame f + w (0 <= w < 1) of F frames in flat arrays (typed or not): rotations
  // slerped, positions blended.
  function poser(s, translated, rotations, rootPath, translations) {
    const q = [0, 0, 0, 0], J = s.rotated.length, T = translated.length;
    const lerp = (v, a, b, out, w) => out.set(v[a] + w * (v[b] - v[a]),
                                              v[a + 1] + w * (v[b + 1] - v[a + 1]),
                                              v[a + 2] + w * (v[b + 2] - v[a + 2]));
    return function (f, w, F) {
      const g = Math.min(f + 1, F - 1);
      for (let k = 0; k < J; ++k) {
        THREE.Quaternion.slerpFlat(q, 0, rotations, (f * J + k) * 4, rotations, (g * J + k) * 4, w);
        s.bones[s.rotated[k]].quaternion.fromArray(q).normalize();
      }
      lerp(rootPath, f * 3, g * 3, s.root.position, w);
      for (let k = 0; k < T; ++k)
        lerp(translations, (f * T + k) * 3, (g * T + k) * 3,
             s.bones[s.rotated[translated[k]]].position, w);
    };
  }

  // One person of the inline blocks: {bones, root, holder, head, forward, setFrame, frames, fps}.
  function fromInline(data) {
    const F = data.frames, s = skeleton(data);
    const rotations = quaternions(data.rotations), rootPath = floats(data.root);
    const translations = floats(data.translations);
    const J = s.rotated.length, T = data.translated.length;
    if (rotations.length !== F * J * 4 || rootPath.length !== F * 3 ||
        translations.length !== F * T * 3)
      throw new Error('motion arrays do not match ' + F + ' frames of ' + J + ' joints');
    const pose = poser(s, data.translated, rotations, rootPath, translations);
    return {bones: s.bones, root: s.root, holder: s.holder, head: s.head, forward: data.forward,
            setFrame: (f, w) => pose(f, w, F), frames: F, fps: data.fps};
  }

  // A person that grows as `socialagent stream` sends frames: `skel` is its header's
  // "skeleton"; push(frame.a or frame.b) appends one frame line's person ({root, rotations
  // [[x, y, z, w]], translations}).
  function fromLive(skel) {
    const s = skeleton(skel), translated = skel.translated || [];
    const rotations = [], rootPath = [], translations = [];
    const pose = poser(s, translated, rotations, rootPath, translations);
    const p = {bones: s.bones, root: s.root, holder: s.holder, head: s.head, forward: skel.forward,
               frames: 0, fps: skel.fps};
    p.setFrame = (f, w) => { if (p.frames > 0) pose(f, w, p.frames); };
    p.push = function (person) {
      if (person.rotations.length !== s.rotated.length)
        throw new Error('a frame of ' + person.rotations.length + ' joints, the skeleton has ' +
                        s.rotated.length);
      for (const q of person.rotations) rotations.push(q[0], q[1], q[2], q[3]);
      rootPath.push(person.root[0], person.root[1], person.root[2]);
      p.lastRoot = person.root;
      for (const t of person.translations || []) translations.push(t[0], t[1], t[2]);
      ++p.frames;
    };
    return p;
  }

  function findHead(bones) {
    return bones.find((b) => /head/i.test(b.name) && !/(end|top)/i.test(b.name)) ||
           bones[bones.length - 1];
  }

  // A parsed glTF (GLTFLoader's result) as people, one per top node of its scene. The nodes
  // keep the file's own names (GLTFLoader makes repeated names unique; both people carry the
  // same joint names), each person's tracks are sampled on its own.
  function fromGltf(gltf) {
    const parser = gltf.parser, scene = gltf.scene;
    const clip = gltf.animations[0];
    if (!clip) throw new Error('the glTF file has no animation');
    // Bind every track to its node while the names are still unique.
    const bound = clip.tracks.map((track) => {
      const parsed = THREE.PropertyBinding.parseTrackName(track.name);
      const node = scene.getObjectByName(parsed.nodeName);
      if (!node) throw new Error('glTF track ' + track.name + ' has no node');
      return {node, property: parsed.propertyName, interpolant: track.createInterpolant(),
              times: track.times};
    });
    scene.traverse((o) => {
      const a = parser.associations.get(o);
      if (a && a.nodes !== undefined && parser.json.nodes[a.nodes].name !== undefined)
        o.name = parser.json.nodes[a.nodes].name;
    });
    const people = scene.children.slice();
    if (!people.length) throw new Error('the glTF scene has no nodes');
    return people.map((top) => {
      const bones = [];
      top.traverse((o) => { if (o !== top) bones.push(o); });
      if (!bones.length) throw new Error('glTF node ' + top.name + ' has no skeleton');
      const inside = new Set(bones);
      const tracks = bound.filter((t) => inside.has(t.node));
      let frames = 1, end = 0;
      for (const t of tracks) {
        frames = Math.max(frames, t.times.length);
        end = Math.max(end, t.times[t.times.length - 1]);
      }
      const fps = frames > 1 && end > 0 ? (frames - 1) / end : 30;
      function setFrame(f, w) {
        const t = (f + w) / fps;
        for (const {node, property, interpolant} of tracks)
          node[property].fromArray(interpolant.evaluate(t));
      }
      const extras = top.userData || {};
      const head = (extras.head && bones.find((b) => b.name === extras.head)) || findHead(bones);
      top.removeFromParent();
      return {bones, root: bones[0], holder: top, head, forward: extras.forward, setFrame, frames,
              fps};
    });
  }

  // Draws a person built by fromInline/fromGltf into `scene` in `colour`; returns the person
  // with pose(t) and remove().
  const up = new THREE.Vector3(0, 1, 0), a = new THREE.Vector3(), b = new THREE.Vector3();
  const qh = new THREE.Quaternion();
  const unit = new THREE.CylinderGeometry(1, 1, 1, 10);
  const ball = new THREE.SphereGeometry(1, 16, 12);
  const cone = new THREE.ConeGeometry(0.3, 1, 12);
  function draw(p, scene, colour) {
    const material = new THREE.MeshLambertMaterial({color: colour});
    const dark = new THREE.MeshLambertMaterial({color: new THREE.Color(colour).multiplyScalar(0.45)});
    const decor = new THREE.Group();
    scene.add(p.holder, decor);
    const limbs = [];
    for (const bone of p.bones) {
      if (!bone.parent || !p.bones.includes(bone.parent)) continue;
      const mesh = new THREE.Mesh(unit, material);
      decor.add(mesh);
      limbs.push({bone, mesh});
    }
    const headMark = new THREE.Mesh(ball, material);
    const nose = new THREE.Mesh(cone, dark);
    const ray = new THREE.Line(
        new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
        new THREE.LineBasicMaterial({color: colour}));
    const contact = new THREE.Mesh(new THREE.CircleGeometry(0.28, 32),
                                   new THREE.MeshBasicMaterial({color: colour, transparent: true,
                                                                opacity: 0.25}));
    contact.rotation.x = -Math.PI / 2;
    decor.add(headMark, nose, ray, contact);
    const forward = new THREE.Vector3().fromArray(p.forward || [0, 0, 1]);
    const facing = new THREE.Vector3(0, 0, 1);
    const HEAD = 0.11, GAZE = 0.6;  // metres: the head's radius, the gaze ray's length
    p.duration = p.frames > 1 ? (p.frames - 1) / p.fps : 0;
    p.facing = facing;  // where the head faces on the floor's plane, as last drawn
    p.nose = nose;
    // Poses the person at time t (seconds) and places the drawn parts.
    p.pose = function (t) {
      const x = Math.max(0, Math.min(t * p.fps, p.frames - 1)), f = Math.floor(x);
      p.setFrame(f, x - f);
      p.holder.updateMatrixWorld(true);
      const thick = 0.035;  // metres, in the scene's frame
      for (const {bone, mesh} of limbs) {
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
      headMark.position.copy(a);
      headMark.scale.setScalar(HEAD);
      // The head's facing (the video's reading, infer/video.cpp): its world rotation times the
      // body's rest forward, made horizontal; kept when the head looks straight up or down.
      b.copy(forward).applyQuaternion(p.head.getWorldQuaternion(qh)).setY(0);
      if (b.lengthSq() > 1e-12) facing.copy(b.normalize());
      nose.position.copy(a).addScaledVector(facing, HEAD + 0.03);
      nose.quaternion.setFromUnitVectors(up, facing);
      nose.scale.set(0.1, 0.09, 0.1);
      const ends = ray.geometry.attributes.position;
      ends.setXYZ(0, a.x, a.y, a.z);
      ends.setXYZ(1, a.x + GAZE * facing.x, a.y, a.z + GAZE * facing.z);
      ends.needsUpdate = true;
      ray.geometry.computeBoundingSphere();
      p.root.getWorldPosition(b);
      contact.position.set(b.x, 0.002, b.z);
    };
    p.showGaze = (on) => { ray.visible = on; };
    p.remove = () => scene.remove(p.holder, decor);
    return p;
  }

  // The scene both pages draw in: a WebGL renderer on `canvas`, light, a floor grid, a camera
  // with orbit controls.
  function stage(canvas) {
    const renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
    renderer.setPixelRatio(1);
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
    return {renderer, scene, camera, controls};
  }

  // The glTF bytes (an ArrayBuffer) parsed by GLTFLoader; resolves to the gltf.
  function parseGltf(buffer) {
    if (!THREE.GLTFLoader) return Promise.reject(new Error('GLTFLoader did not load'));
    return new Promise((ok, fail) => {
      const bad = (e) => fail(new Error('not a glTF file: ' + (e.message || e)));
      try {
        new THREE.GLTFLoader().parse(buffer, '', ok, bad);  // throws on text that is not JSON
      } catch (e) {
        bad(e);
      }
    });
  }

  window.ViewerPeople = {fromInline, fromLive, fromGltf, draw, stage, parseGltf, bytes};
})();
