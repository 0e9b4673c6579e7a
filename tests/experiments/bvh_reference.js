// In a test page after three.js and its BVHLoader: window.bvhReference(text) reads a BVH as
// three.js does, as the independent reading the browser tests compare against. BVHLoader adds
// position channels to the OFFSET where BVH readers (Blender, this project) replace it: taken
// back out. Returns {bvh, holder, mixer}: the bones under `holder`, played by `mixer`.
window.bvhReference = function (text) {
  const bvh = new THREE.BVHLoader().parse(text);
  const positioned = new Set();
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
    for (let k = 0; k + 2 < v.length; k += 3)
      v[k] -= bone.position.x, v[k + 1] -= bone.position.y, v[k + 2] -= bone.position.z;
  }
  const holder = new THREE.Group();
  holder.add(bvh.skeleton.bones[0]);
  holder.skeleton = bvh.skeleton;  // the tracks name ".bones[...]": bound through it
  const mixer = new THREE.AnimationMixer(holder);
  mixer.clipAction(bvh.clip).play();
  return {bvh, holder, mixer};
};
