#include "data/smpl/smpl.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>

#include "core/errors.h"

namespace sa {
namespace {

using Vec = Eigen::Vector3d;

const std::vector<std::string> kBody = {
    "pelvis",     "left_hip",    "right_hip",    "spine1",     "left_knee",     "right_knee",
    "spine2",     "left_ankle",  "right_ankle",  "spine3",     "left_foot",     "right_foot",
    "neck",       "left_collar", "right_collar", "head",       "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist",   "right_wrist"};
const std::vector<int> kBodyParents = {-1, 0, 0, 0, 1,  2,  3,  4,  5,  6,  7,
                                       8,  9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
// Per hand, in the models' order: three joints per finger, each under the one before, the
// first under the wrist.
const char* kFingers[] = {"index", "middle", "pinky", "ring", "thumb"};

struct Tree {
  std::vector<std::string> names;
  std::vector<int> parents;
};

Tree make_tree(SmplModel model) {
  Tree t{kBody, kBodyParents};
  if (model == SmplModel::kSmplX) {
    for (const char* n : {"jaw", "left_eye_smplhf", "right_eye_smplhf"}) {
      t.names.push_back(n);
      t.parents.push_back(15);  // the head
    }
  }
  for (int side = 0; side < 2; ++side) {
    const int wrist = side ? 21 : 20;
    for (const char* f : kFingers)
      for (int k = 1; k <= 3; ++k) {
        t.names.push_back(fmt::format("{}_{}{}", side ? "right" : "left", f, k));
        t.parents.push_back(k == 1 ? wrist : static_cast<int>(t.names.size()) - 2);
      }
  }
  return t;
}

const Tree& tree(SmplModel model) {
  static const Tree h = make_tree(SmplModel::kSmplH), x = make_tree(SmplModel::kSmplX);
  return model == SmplModel::kSmplH ? h : x;
}

// The neutral skeleton's offsets from the parent (metres, the left side; the right mirrors x).
const std::map<std::string, Vec>& neutral_offsets() {
  static const std::map<std::string, Vec> o = {{"pelvis", {0.0, -0.24, 0.03}},
                                               {"left_hip", {0.06, -0.09, -0.01}},
                                               {"spine1", {0.0, 0.11, -0.02}},
                                               {"left_knee", {0.04, -0.38, 0.0}},
                                               {"spine2", {0.0, 0.13, 0.0}},
                                               {"left_ankle", {-0.01, -0.40, -0.04}},
                                               {"spine3", {0.0, 0.05, 0.02}},
                                               {"left_foot", {0.02, -0.06, 0.12}},
                                               {"neck", {0.0, 0.21, -0.03}},
                                               {"left_collar", {0.07, 0.11, -0.01}},
                                               {"head", {0.0, 0.09, 0.05}},
                                               {"left_shoulder", {0.11, 0.04, -0.01}},
                                               {"left_elbow", {0.26, -0.01, -0.02}},
                                               {"left_wrist", {0.25, 0.01, 0.0}},
                                               {"jaw", {0.0, -0.01, 0.02}},
                                               {"left_eye_smplhf", {0.03, 0.06, 0.08}},
                                               {"left_index1", {0.09, -0.005, 0.025}},
                                               {"left_index2", {0.035, 0.0, 0.0}},
                                               {"left_index3", {0.025, 0.0, 0.0}},
                                               {"left_middle1", {0.095, 0.0, 0.005}},
                                               {"left_middle2", {0.035, 0.0, 0.0}},
                                               {"left_middle3", {0.025, 0.0, 0.0}},
                                               {"left_pinky1", {0.08, -0.01, -0.035}},
                                               {"left_pinky2", {0.02, 0.0, 0.0}},
                                               {"left_pinky3", {0.018, 0.0, 0.0}},
                                               {"left_ring1", {0.09, -0.005, -0.015}},
                                               {"left_ring2", {0.03, 0.0, 0.0}},
                                               {"left_ring3", {0.022, 0.0, 0.0}},
                                               {"left_thumb1", {0.03, -0.015, 0.03}},
                                               {"left_thumb2", {0.03, 0.0, 0.02}},
                                               {"left_thumb3", {0.025, 0.0, 0.01}}};
  return o;
}

// The End Sites: a joint with no child gets one along its parent's bone (the fingertips), the
// head's top, the feet's toes.
void add_end_sites(Skeleton& s, double unit) {
  std::vector<bool> has_child(s.size(), false);
  for (int j = 0; j < s.size(); ++j)
    if (s.parents[j] >= 0) has_child[s.parents[j]] = true;
  s.end_sites.assign(s.size(), std::nullopt);
  for (int j = 0; j < s.size(); ++j) {
    const std::string& n = s.names[j];
    if (n == "head") {
      s.end_sites[j] = Vec(0, 0.12 * unit, 0);
    } else if (n == "left_foot" || n == "right_foot") {
      s.end_sites[j] = Vec(0, 0, 0.05 * unit);
    } else if (!has_child[j] && n.find("eye") == std::string::npos && n != "jaw") {
      s.end_sites[j] = 0.8 * s.offsets[j];
    }
  }
}

const NpyArray& need(const std::map<std::string, NpyArray>& a, const std::string& key,
                     const std::string& path) {
  auto it = a.find(key);
  if (it == a.end()) throw InputError(fmt::format("{}: no '{}' array", path, key));
  if (it->second.is_string())
    throw InputError(fmt::format("{}: '{}' holds text, not numbers", path, key));
  return it->second;
}

// An array of `frames` x `width` (any shape whose first axis is frames and the rest multiply to
// width); InputError naming the key otherwise.
const NpyArray& per_frame(const std::map<std::string, NpyArray>& a, const std::string& key,
                          const std::string& path, int64_t frames, int64_t width) {
  const NpyArray& v = need(a, key, path);
  if (v.shape.empty() || v.shape[0] != frames || v.size() != frames * width)
    throw InputError(fmt::format("{}: '{}' has shape ({}), where {} frames of {} values were due",
                                 path, key, fmt::join(v.shape, ", "), frames, width));
  return v;
}

}  // namespace

const char* smpl_model_name(SmplModel model) {
  return model == SmplModel::kSmplH ? "smplh" : "smplx";
}
const std::vector<std::string>& smpl_joint_names(SmplModel model) { return tree(model).names; }
const std::vector<int>& smpl_parents(SmplModel model) { return tree(model).parents; }
int smpl_joint_count(SmplModel model) { return static_cast<int>(tree(model).names.size()); }

std::optional<SmplModel> smpl_model_for_joints(int joints) {
  if (joints == 52) return SmplModel::kSmplH;
  if (joints == 55) return SmplModel::kSmplX;
  return std::nullopt;
}

Eigen::Quaterniond axis_angle_to_quaternion(const Vec& v) {
  const double a = v.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, v / a));
}

Vec quaternion_to_axis_angle(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2 * q.vec();
  return 2 * std::atan2(s, q.w()) * q.vec() / s;
}

SmplRest smpl_neutral_rest(SmplModel model) {
  const Tree& t = tree(model);
  const auto& o = neutral_offsets();
  SmplRest r;
  r.model = model;
  r.source = "the neutral skeleton (docs/data.md: this project's proportions, not the model's)";
  r.joints.resize(t.names.size());
  for (size_t j = 0; j < t.names.size(); ++j) {
    std::string n = t.names[j];
    bool right = n.rfind("right_", 0) == 0;
    if (right) n = "left_" + n.substr(6);
    Vec off = o.at(n);
    if (right) off.x() = -off.x();
    r.joints[j] = t.parents[j] < 0 ? off : Vec(r.joints[t.parents[j]] + off);
  }
  return r;
}

SmplModelFile read_smpl_model_file(const std::string& path, SmplModel model) {
  const auto a = read_npz(path);
  const int J = smpl_joint_count(model);
  const NpyArray& vt = need(a, "v_template", path);
  const NpyArray& jr = need(a, "J_regressor", path);
  const NpyArray& kt = need(a, "kintree_table", path);
  if (vt.shape.size() != 2 || vt.shape[1] != 3)
    throw InputError(fmt::format("{}: 'v_template' has shape ({}), not (vertices, 3)", path,
                                 fmt::join(vt.shape, ", ")));
  const int64_t V = vt.shape[0];
  if (jr.shape.size() != 2 || jr.shape[0] != J || jr.shape[1] != V)
    throw InputError(fmt::format("{}: 'J_regressor' has shape ({}), not ({}, {}) for {}", path,
                                 fmt::join(jr.shape, ", "), J, V, smpl_model_name(model)));
  if (kt.shape.size() != 2 || kt.shape[0] != 2 || kt.shape[1] != J)
    throw InputError(fmt::format("{}: 'kintree_table' has shape ({}), not (2, {})", path,
                                 fmt::join(kt.shape, ", "), J));
  for (int j = 1; j < J; ++j)
    if (static_cast<int>(kt.values[j]) != smpl_parents(model)[j])
      throw InputError(
          fmt::format("{}: 'kintree_table' puts joint {} under {}, where {} puts {} under {}", path,
                      j, static_cast<int>(kt.values[j]), smpl_model_name(model),
                      smpl_joint_names(model)[j], smpl_parents(model)[j]));
  const NpyArray* sd = nullptr;
  if (a.count("shapedirs")) {
    sd = &need(a, "shapedirs", path);
    if (sd->shape.size() != 3 || sd->shape[0] != V || sd->shape[1] != 3)
      throw InputError(fmt::format("{}: 'shapedirs' has shape ({}), not ({}, 3, K)", path,
                                   fmt::join(sd->shape, ", "), V));
  }
  // The joints are linear in the shape: J_regressor (v_template + shapedirs b) = base + dirs b.
  SmplModelFile m;
  m.path = path;
  m.model = model;
  m.vertices = V;
  const int64_t K = sd ? sd->shape[2] : 0;
  m.base = Eigen::VectorXd::Zero(3 * J);
  m.dirs = Eigen::MatrixXd::Zero(3 * J, K);
  for (int j = 0; j < J; ++j)
    for (int64_t v = 0; v < V; ++v) {
      const double w = jr.values[j * V + v];
      if (w == 0) continue;
      for (int c = 0; c < 3; ++c) {
        m.base[3 * j + c] += w * vt.values[v * 3 + c];
        for (int64_t k = 0; k < K; ++k) m.dirs(3 * j + c, k) += w * sd->values[(v * 3 + c) * K + k];
      }
    }
  return m;
}

SmplRest smpl_rest(const SmplModelFile& file, const std::vector<double>& betas) {
  const int J = smpl_joint_count(file.model);
  const int used =
      static_cast<int>(std::min<int64_t>(file.dirs.cols(), static_cast<int64_t>(betas.size())));
  if (!betas.empty() && file.dirs.cols() == 0)
    throw InputError(fmt::format("{}: no 'shapedirs' array for the take's betas", file.path));
  const Eigen::VectorXd joints =
      file.base + file.dirs.leftCols(used) * Eigen::Map<const Eigen::VectorXd>(betas.data(), used);
  SmplRest r;
  r.model = file.model;
  for (int j = 0; j < J; ++j) r.joints.push_back(joints.segment<3>(3 * j));
  r.source = fmt::format("{} ({} vertices, {} of {} shape parameters)", file.path, file.vertices,
                         used, betas.size());
  return r;
}

SmplRest smpl_rest_from_model_file(const std::string& path, SmplModel model,
                                   const std::vector<double>& betas) {
  return smpl_rest(read_smpl_model_file(path, model), betas);
}

SmplTake read_smpl_take(const std::string& path, double fps_if_unknown) {
  const auto a = read_npz(path);
  SmplTake t;
  if (a.count("poses")) {
    t.layout = "beat2";
    const NpyArray& poses = need(a, "poses", path);
    if (poses.shape.size() != 2 || poses.shape[1] % 3 != 0)
      throw InputError(fmt::format("{}: 'poses' has shape ({}), not (frames, 3 x joints)", path,
                                   fmt::join(poses.shape, ", ")));
    const int joints = static_cast<int>(poses.shape[1] / 3);
    const auto model = smpl_model_for_joints(joints);
    if (!model)
      throw InputError(fmt::format(
          "{}: 'poses' is {} wide ({} joints): neither SMPL-X's 165 (55 joints) nor SMPL-H's 156 "
          "(52)",
          path, poses.shape[1], joints));
    t.model = *model;
    t.frames = static_cast<int>(poses.shape[0]);
    const NpyArray& trans = per_frame(a, "trans", path, t.frames, 3);
    for (int f = 0; f < t.frames; ++f) {
      for (int j = 0; j < joints; ++j)
        t.axis_angle.emplace_back(poses.values[(f * joints + j) * 3],
                                  poses.values[(f * joints + j) * 3 + 1],
                                  poses.values[(f * joints + j) * 3 + 2]);
      t.translation.emplace_back(trans.values[f * 3], trans.values[f * 3 + 1],
                                 trans.values[f * 3 + 2]);
    }
    if (a.count("betas")) t.betas = need(a, "betas", path).values;
    const auto rate = a.find("mocap_frame_rate");
    if (rate == a.end()) throw InputError(fmt::format("{}: no 'mocap_frame_rate' array", path));
    if (rate->second.is_string() || rate->second.size() != 1 || !(rate->second.values[0] > 0))
      throw InputError(
          fmt::format("{}: 'mocap_frame_rate' is not a number of frames a second ({})", path,
                      rate->second.is_string() ? rate->second.strings.front()
                                               : fmt::format("{} values", rate->second.size())));
    t.fps = rate->second.values[0];
    t.valid.assign(t.frames, true);
    return t;
  }
  if (a.count("smplh:body_pose") || a.count("smplh:global_orient")) {
    t.layout = "seamless";
    t.model = SmplModel::kSmplH;
    const NpyArray& orient = need(a, "smplh:global_orient", path);
    if (orient.shape.empty())
      throw InputError(fmt::format("{}: 'smplh:global_orient' is a scalar", path));
    t.frames = static_cast<int>(orient.shape[0]);
    per_frame(a, "smplh:global_orient", path, t.frames, 3);
    const NpyArray& body = per_frame(a, "smplh:body_pose", path, t.frames, 21 * 3);
    const NpyArray& left = per_frame(a, "smplh:left_hand_pose", path, t.frames, 15 * 3);
    const NpyArray& right = per_frame(a, "smplh:right_hand_pose", path, t.frames, 15 * 3);
    const NpyArray& trans = per_frame(a, "smplh:translation", path, t.frames, 3);
    const NpyArray& valid = per_frame(a, "smplh:is_valid", path, t.frames, 1);
    auto v3 = [](const NpyArray& x, int64_t i) {
      return Vec(x.values[i * 3], x.values[i * 3 + 1], x.values[i * 3 + 2]);
    };
    for (int f = 0; f < t.frames; ++f) {
      t.axis_angle.push_back(v3(orient, f));
      for (int j = 0; j < 21; ++j) t.axis_angle.push_back(v3(body, f * 21 + j));
      for (int j = 0; j < 15; ++j) t.axis_angle.push_back(v3(left, f * 15 + j));
      for (int j = 0; j < 15; ++j) t.axis_angle.push_back(v3(right, f * 15 + j));
      t.translation.push_back(v3(trans, f));
      t.valid.push_back(valid.values[f] != 0);
    }
    t.fps = fps_if_unknown;
    if (a.count("smplh:betas")) t.betas = need(a, "smplh:betas", path).values;
    return t;
  }
  throw InputError(
      fmt::format("{}: neither BEAT2's layout ('poses', 'trans', ...) nor Seamless Interaction's "
                  "('smplh:body_pose', ...)",
                  path));
}

Motion smpl_take_to_motion(const SmplTake& take, const SmplRest& rest, double unit) {
  const Tree& t = tree(take.model);
  const int J = static_cast<int>(t.names.size());
  if (static_cast<int>(rest.joints.size()) != J || rest.model != take.model)
    throw std::invalid_argument("smpl_take_to_motion: the rest skeleton is another model's");
  const double k = 1.0 / unit;  // metres to the file's unit
  // The joints in the order a BVH lists them (depth first, children by the model's index), so
  // this Motion is the one its BVH reads back as: both hips come before either knee in the
  // model's order, not in a file's.
  std::vector<int> order, place(J, -1);
  std::function<void(int)> visit = [&](int j) {
    place[j] = static_cast<int>(order.size());
    order.push_back(j);
    for (int c = j + 1; c < J; ++c)
      if (t.parents[c] == j) visit(c);
  };
  visit(0);
  Motion m;
  m.fps = take.fps;
  m.frames = take.frames;
  for (int j : order) {
    const int p = t.parents[j];
    m.skeleton.names.push_back(t.names[j]);
    m.skeleton.parents.push_back(p < 0 ? -1 : place[p]);
    m.skeleton.offsets.push_back(k *
                                 (p < 0 ? rest.joints[j] : Vec(rest.joints[j] - rest.joints[p])));
  }
  add_end_sites(m.skeleton, k);
  m.rotations.reserve(static_cast<size_t>(take.frames) * J);
  for (int f = 0; f < take.frames; ++f) {
    for (int j : order)
      m.rotations.push_back(
          axis_angle_to_quaternion(take.axis_angle[static_cast<size_t>(f) * J + j]));
    m.root_positions.push_back(k * (take.translation[f] + rest.joints[0]));
  }
  return m;
}

SmplTake motion_to_smpl_take(const Motion& motion, SmplModel model, double unit,
                             const std::string& what) {
  const Tree& t = tree(model);
  const int J = static_cast<int>(t.names.size());
  std::vector<int> at(J);
  for (int j = 0; j < J; ++j) {
    at[j] = motion.skeleton.find(t.names[j]);
    if (at[j] < 0)
      throw InputError(fmt::format("{}: no joint '{}', which {} has: not an {} skeleton", what,
                                   t.names[j], smpl_model_name(model), smpl_model_name(model)));
  }
  SmplTake take;
  take.model = model;
  take.frames = motion.frames;
  take.fps = motion.fps;
  take.layout = model == SmplModel::kSmplH ? "seamless" : "beat2";
  const Vec pelvis = unit * motion.skeleton.offsets[at[0]];
  for (int f = 0; f < motion.frames; ++f) {
    for (int j = 0; j < J; ++j)
      take.axis_angle.push_back(quaternion_to_axis_angle(motion.rot(f, at[j])));
    take.translation.push_back(unit * motion.root_positions[f] - pelvis);
  }
  take.valid.assign(motion.frames, true);
  return take;
}

std::vector<Vec> smpl_rest_of_motion(const Motion& motion, SmplModel model, double unit,
                                     const std::string& what) {
  const Tree& t = tree(model);
  const int J = static_cast<int>(t.names.size());
  std::vector<Vec> rest(J);
  for (int j = 0; j < J; ++j) {
    const int k = motion.skeleton.find(t.names[j]);
    if (k < 0)
      throw InputError(
          fmt::format("{}: no joint '{}', which {} has", what, t.names[j], smpl_model_name(model)));
    const Vec off = unit * motion.skeleton.offsets[k];
    rest[j] = t.parents[j] < 0 ? off : Vec(rest[t.parents[j]] + off);
  }
  return rest;
}

std::vector<double> fit_smpl_betas(const SmplModelFile& file, const std::vector<Vec>& rest,
                                   int max_betas, double* residual) {
  const int J = smpl_joint_count(file.model);
  if (static_cast<int>(rest.size()) != J || file.dirs.cols() == 0)
    throw InputError(
        fmt::format("{}: no shape directions to fit {} joints with", file.path, rest.size()));
  const Eigen::MatrixXd A = file.dirs.leftCols(std::min<int64_t>(file.dirs.cols(), max_betas));
  Eigen::VectorXd y(3 * J);
  for (int j = 0; j < J; ++j) y.segment<3>(3 * j) = rest[j] - file.base.segment<3>(3 * j);
  const Eigen::VectorXd b = A.colPivHouseholderQr().solve(y);
  if (residual) {
    const Eigen::VectorXd miss = A * b - y;
    double worst = 0;
    for (int j = 0; j < J; ++j) worst = std::max(worst, miss.segment<3>(3 * j).norm());
    *residual = worst;
  }
  return std::vector<double>(b.data(), b.data() + b.size());
}

std::map<std::string, NpyArray> smpl_take_arrays(const SmplTake& take) {
  const int J = smpl_joint_count(take.model), F = take.frames;
  auto rows = [&](int j0, int n) {
    std::vector<double> v;
    for (int f = 0; f < F; ++f)
      for (int j = j0; j < j0 + n; ++j)
        for (int c = 0; c < 3; ++c) v.push_back(take.axis_angle[static_cast<size_t>(f) * J + j][c]);
    return v;
  };
  std::vector<double> trans;
  for (const Vec& p : take.translation) trans.insert(trans.end(), {p.x(), p.y(), p.z()});
  std::map<std::string, NpyArray> out;
  if (take.layout == "seamless") {
    out["smplh:global_orient"] = npy_array({F, 3}, rows(0, 1));
    out["smplh:body_pose"] = npy_array({F, 21, 3}, rows(1, 21));
    out["smplh:left_hand_pose"] = npy_array({F, 15, 3}, rows(22, 15));
    out["smplh:right_hand_pose"] = npy_array({F, 15, 3}, rows(37, 15));
    out["smplh:translation"] = npy_array({F, 3}, trans);
    std::vector<double> valid;
    for (bool b : take.valid) valid.push_back(b ? 1.0 : 0.0);
    out["smplh:is_valid"] = npy_array({F}, valid);
    return out;
  }
  out["poses"] = npy_array({F, 3 * J}, rows(0, J));
  out["trans"] = npy_array({F, 3}, trans);
  std::vector<double> betas = take.betas;
  betas.resize(std::max<size_t>(betas.size(), 300), 0.0);
  out["betas"] = npy_array({static_cast<int64_t>(betas.size())}, betas);
  out["expressions"] = npy_array({F, 100}, std::vector<double>(static_cast<size_t>(F) * 100, 0.0));
  out["model"] = npy_string(smpl_model_name(take.model));
  out["gender"] = npy_string("neutral");
  out["mocap_frame_rate"] = npy_array({}, {take.fps});
  return out;
}

}  // namespace sa
