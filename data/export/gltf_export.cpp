#include "data/export/gltf_export.h"

#include <tiny_gltf.h>

#include <cstring>
#include <sstream>

#include "core/errors.h"
#include "core/fs_util.h"
#include "data/motion/head_axis.h"
#include "data/motion/joint_sets.h"

namespace sa {
namespace {

// Appends float data as a buffer view and an accessor of `type` (TINYGLTF_TYPE_*); returns the
// accessor's index.
int add_floats(tinygltf::Model& m, const std::vector<float>& values, int type, int components,
               bool min_max = false) {
  std::vector<unsigned char>& data = m.buffers[0].data;
  while (data.size() % 4) data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = values.size() * sizeof(float);
  data.resize(data.size() + view.byteLength);
  std::memcpy(data.data() + view.byteOffset, values.data(), view.byteLength);
  m.bufferViews.push_back(view);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.count = values.size() / components;
  a.type = type;
  if (min_max && !values.empty()) {  // the samplers' input must state its range
    a.minValues = {*std::min_element(values.begin(), values.end())};
    a.maxValues = {*std::max_element(values.begin(), values.end())};
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

void add_channel(tinygltf::Model& m, tinygltf::Animation& anim, int node, const char* path,
                 int input, int output) {
  tinygltf::AnimationSampler s;
  s.input = input;
  s.output = output;
  s.interpolation = "LINEAR";
  anim.samplers.push_back(s);
  tinygltf::AnimationChannel c;
  c.sampler = static_cast<int>(anim.samplers.size()) - 1;
  c.target_node = node;
  c.target_path = path;
  anim.channels.push_back(c);
}

std::vector<double> vec(const Eigen::Vector3d& v, double scale) {
  return {v.x() * scale, v.y() * scale, v.z() * scale};
}

// One person: its nodes (joints, then end sites) and its channels; returns its top node.
int add_person(tinygltf::Model& m, tinygltf::Animation& anim, const GltfPerson& person,
               double scale) {
  const Motion& mo = person.motion;
  const Skeleton& s = mo.skeleton;
  const int J = s.size(), F = mo.frames;
  tinygltf::Node top;
  top.name = person.name;
  // Where the head faces (read by the report's viewer; other readers keep extras as custom
  // properties): the head's world rotation times `forward`, made horizontal.
  const Eigen::Vector3d forward = drawn_head_axis(s, person.head_axis);
  tinygltf::Value::Object extras;
  extras["head"] = tinygltf::Value(s.names[head_joint(s)]);
  extras["forward"] = tinygltf::Value(tinygltf::Value::Array{
      tinygltf::Value(forward.x()), tinygltf::Value(forward.y()), tinygltf::Value(forward.z())});
  top.extras = tinygltf::Value(extras);
  const int top_index = static_cast<int>(m.nodes.size());
  m.nodes.push_back(top);
  const int first = static_cast<int>(m.nodes.size());
  for (int j = 0; j < J; ++j) {
    tinygltf::Node n;
    n.name = s.names[j];
    n.translation = vec(j == 0 && F > 0 ? mo.root_positions[0] : s.offsets[j], scale);
    if (F > 0) {
      const Eigen::Quaterniond& q = mo.rot(0, j);
      n.rotation = {q.x(), q.y(), q.z(), q.w()};
    }
    m.nodes.push_back(n);
  }
  for (int j = 0; j < J; ++j) {
    const int p = s.parents[j];
    (p < 0 ? m.nodes[top_index] : m.nodes[first + p]).children.push_back(first + j);
    if (j < static_cast<int>(s.end_sites.size()) && s.end_sites[j]) {
      tinygltf::Node e;
      e.name = s.names[j] + "_end";
      e.translation = vec(*s.end_sites[j], scale);
      m.nodes.push_back(e);
      m.nodes[first + j].children.push_back(static_cast<int>(m.nodes.size()) - 1);
    }
  }
  if (F == 0) return top_index;
  std::vector<float> times(F);
  for (int f = 0; f < F; ++f) times[f] = static_cast<float>(f / mo.fps);
  const int input = add_floats(m, times, TINYGLTF_TYPE_SCALAR, 1, true);
  for (int j = 0; j < J; ++j) {
    std::vector<float> q(static_cast<size_t>(F) * 4);
    for (int f = 0; f < F; ++f) {
      Eigen::Quaterniond r = mo.rot(f, j).normalized();
      // Keep neighbouring frames on one hemisphere, so LINEAR interpolates the short way.
      if (f > 0 && r.coeffs().dot(
                       Eigen::Vector4d(q[4 * f - 4], q[4 * f - 3], q[4 * f - 2], q[4 * f - 1])) < 0)
        r.coeffs() = -r.coeffs();
      for (int c = 0; c < 4; ++c) q[4 * f + c] = static_cast<float>(r.coeffs()[c]);
    }
    add_channel(m, anim, first + j, "rotation", input, add_floats(m, q, TINYGLTF_TYPE_VEC4, 4));
  }
  const std::vector<int> slots = mo.translation_slots();
  for (int j = 0; j < J; ++j) {
    if (j != 0 && slots[j] < 0) continue;
    std::vector<float> t(static_cast<size_t>(F) * 3);
    for (int f = 0; f < F; ++f) {
      const Eigen::Vector3d v = j == 0 ? mo.root_positions[f] : mo.translation(f, slots[j]);
      for (int c = 0; c < 3; ++c) t[3 * f + c] = static_cast<float>(v[c] * scale);
    }
    add_channel(m, anim, first + j, "translation", input, add_floats(m, t, TINYGLTF_TYPE_VEC3, 3));
  }
  return top_index;
}

}  // namespace

void write_glb(const std::string& path, const std::vector<GltfPerson>& people, double scale) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "socialagent export";
  m.buffers.resize(1);
  tinygltf::Animation anim;
  anim.name = "conversation";
  tinygltf::Scene scene;
  scene.name = "conversation";
  for (const GltfPerson& p : people) scene.nodes.push_back(add_person(m, anim, p, scale));
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  if (!anim.channels.empty()) m.animations.push_back(anim);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, out, false, true))
    throw InputError(path + ": tinygltf could not write the scene");
  write_file_atomic(path, out.str());
}

}  // namespace sa
