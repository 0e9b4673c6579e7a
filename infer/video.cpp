#include "infer/video.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/fs_util.h"
#include "data/audio/audio_io.h"
#include "data/motion/head_axis.h"
#include "data/motion/joint_sets.h"

namespace sa {
namespace {

using Vec3 = Eigen::Vector3d;

// The two people's colours (BGR): A orange, B blue, as in the report's 3D viewer.
const cv::Scalar kColour[2] = {cv::Scalar(46, 87, 228), cv::Scalar(222, 134, 46)};

// A pinhole camera looking from `eye` at `target`, y up.
struct Camera {
  Vec3 eye, right, up, forward;
  double focal = 1, cx = 0, cy = 0;
  Camera(const Vec3& e, const Vec3& target, double fov_deg, int width, int height) : eye(e) {
    forward = (target - eye).normalized();
    right = forward.cross(Vec3::UnitY()).normalized();
    up = right.cross(forward);
    focal = 0.5 * height / std::tan(0.5 * fov_deg * M_PI / 180);
    cx = 0.5 * width, cy = 0.5 * height;
  }
  double depth(const Vec3& p) const { return (p - eye).dot(forward); }
  cv::Point project(const Vec3& p) const {
    Vec3 d = p - eye;
    double z = std::max(d.dot(forward), 0.05);
    return {static_cast<int>(std::lround(cx + focal * d.dot(right) / z)),
            static_cast<int>(std::lround(cy - focal * d.dot(up) / z))};
  }
  // Pixels that `metres` span at point `p`.
  double pixels(double metres, const Vec3& p) const {
    return focal * metres / std::max(depth(p), 0.05);
  }
};

// Centred moving average over +-`half` frames (edges use what they have): the camera moves
// smoothly with the pair instead of shaking with every step.
std::vector<Vec3> smooth(const std::vector<Vec3>& v, int half) {
  std::vector<Vec3> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (int k = -half; k <= half; ++k) {
      long j = static_cast<long>(i) + k;
      if (j < 0 || j >= static_cast<long>(v.size())) continue;
      sum += v[j], ++n;
    }
    out[i] = sum / n;
  }
  return out;
}

void draw_floor(cv::Mat& img, const Camera& cam, const Vec3& centre) {
  const double half = 6, step = 0.5;
  const double x0 = std::round(centre.x() / step) * step, z0 = std::round(centre.z() / step) * step;
  for (double d = -half; d <= half + 1e-9; d += step) {
    const bool major = std::fmod(std::abs(d + x0), 1.0) < 1e-6;
    const cv::Scalar c = major ? cv::Scalar(200, 200, 200) : cv::Scalar(225, 225, 225);
    const Vec3 lines[2][2] = {{{x0 + d, 0, z0 - half}, {x0 + d, 0, z0 + half}},
                              {{x0 - half, 0, z0 + d}, {x0 + half, 0, z0 + d}}};
    for (const auto& l : lines) {
      // Clip to the part in front of the camera.
      Vec3 p = l[0], q = l[1];
      double dp = cam.depth(p), dq = cam.depth(q);
      if (dp < 0.2 && dq < 0.2) continue;
      if (dp < 0.2) p = p + (q - p) * ((0.2 - dp) / (dq - dp));
      if (dq < 0.2) q = q + (p - q) * ((0.2 - dq) / (dp - dq));
      cv::line(img, cam.project(p), cam.project(q), c, 1, cv::LINE_AA);
    }
  }
}

// A translucent disc on the floor under the body: where the person stands (a contact mark).
void draw_contact(cv::Mat& img, const Camera& cam, const Vec3& root, const cv::Scalar& colour) {
  std::vector<cv::Point> ring;
  for (int k = 0; k < 32; ++k) {
    double a = 2 * M_PI * k / 32;
    ring.push_back(cam.project({root.x() + 0.3 * std::cos(a), 0, root.z() + 0.3 * std::sin(a)}));
  }
  cv::Mat overlay = img.clone();
  cv::fillConvexPoly(overlay, ring, colour * 0.55 + cv::Scalar(110, 110, 110), cv::LINE_AA);
  cv::addWeighted(overlay, 0.45, img, 0.55, 0, img);
}

// Where a head faces: `facing` a horizontal unit vector (the head's forward on the floor).
struct HeadPose {
  Vec3 centre, facing;
};

void draw_body(cv::Mat& img, const Camera& cam, const std::vector<Vec3>& pos, const Skeleton& s,
               const HeadPose& head, int head_joint, const cv::Scalar& colour) {
  for (int j = 1; j < s.size(); ++j) {
    if (j == head_joint) continue;  // the head's bone is drawn with the head, below
    const Vec3 mid = 0.5 * (pos[j] + pos[s.parents[j]]);
    const int thick = std::max(2, static_cast<int>(std::lround(cam.pixels(0.06, mid))));
    cv::line(img, cam.project(pos[j]), cam.project(pos[s.parents[j]]), colour, thick, cv::LINE_AA);
  }
  if (head_joint > 0) {
    const Vec3 neck = pos[s.parents[head_joint]];
    const Vec3 mid = 0.5 * (pos[head_joint] + neck);
    const int thick = std::max(2, static_cast<int>(std::lround(cam.pixels(0.06, mid))));
    cv::line(img, cam.project(pos[head_joint]), cam.project(neck), colour, thick, cv::LINE_AA);
  }
  // The head, with a nose: a wedge from the head's front edge 0.12 m along its facing, drawn
  // behind the head when the head faces away from the camera; and a short gaze ray.
  const Vec3 c = head.centre, f = head.facing;
  const Vec3 side = f.cross(Vec3::UnitY()).normalized();
  const double radius = 0.11;
  const int r = std::max(4, static_cast<int>(std::lround(cam.pixels(radius, c))));
  const cv::Scalar dark = colour * 0.55;
  auto nose = [&] {
    std::vector<cv::Point> wedge = {cam.project(c + 0.8 * radius * f + 0.05 * side),
                                    cam.project(c + (radius + 0.12) * f - Vec3(0, 0.02, 0)),
                                    cam.project(c + 0.8 * radius * f - 0.05 * side)};
    cv::fillConvexPoly(img, wedge, dark, cv::LINE_AA);
  };
  const bool towards_camera = f.dot(cam.eye - c) > 0;
  cv::line(img, cam.project(c + radius * f), cam.project(c + 0.55 * f), dark, 1, cv::LINE_AA);
  if (!towards_camera) nose();
  cv::circle(img, cam.project(c), r, colour, -1, cv::LINE_AA);
  cv::circle(img, cam.project(c), r, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  // Eyes: two dots on the face's side of the head, visible when it faces the camera.
  if (towards_camera) {
    for (double s_ : {-1.0, 1.0}) {
      const Vec3 eye = c + 0.75 * radius * f + s_ * 0.045 * side + Vec3(0, 0.025, 0);
      cv::circle(img, cam.project(eye), std::max(1, r / 6), cv::Scalar(30, 30, 30), -1,
                 cv::LINE_AA);
    }
    nose();
  }
}

// The top view inset: both people from above, turned with the camera (its view direction up,
// its right to the right, so A and B keep their sides), 3 m across its height.
void draw_top(cv::Mat& img, const cv::Rect& box, const std::vector<Vec3>* pos,
              const Skeleton* skeleton, const HeadPose* heads, const Vec3& centre,
              const Camera& cam) {
  const Vec3 right = Vec3(cam.right.x(), 0, cam.right.z()).normalized();
  const Vec3 ahead = Vec3(cam.forward.x(), 0, cam.forward.z()).normalized();
  cv::Mat roi = img(box);
  roi.setTo(cv::Scalar(245, 245, 245));
  cv::rectangle(img, box, cv::Scalar(150, 150, 150), 1);
  const double scale = box.height / 3.0;
  auto at = [&](const Vec3& p) {
    const Vec3 d = p - centre;
    return cv::Point(box.x + box.width / 2 + static_cast<int>(d.dot(right) * scale),
                     box.y + box.height / 2 - static_cast<int>(d.dot(ahead) * scale));
  };
  for (int p = 0; p < 2; ++p) {
    for (int j = 1; j < skeleton[p].size(); ++j)
      cv::line(img, at(pos[p][j]), at(pos[p][skeleton[p].parents[j]]), kColour[p], 2, cv::LINE_AA);
  }
  // Each head's facing: a dot and a 0.6 m ray, the gaze seen from above.
  for (int p = 0; p < 2; ++p) {
    cv::line(img, at(heads[p].centre), at(heads[p].centre + 0.6 * heads[p].facing),
             kColour[p] * 0.6, 2, cv::LINE_AA);
    cv::circle(img, at(heads[p].centre), 5, kColour[p] * 0.6, -1, cv::LINE_AA);
  }
  cv::putText(img, "top", {box.x + 6, box.y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
}

std::string mix_audio(const VideoOptions& o, const std::string& dir) {
  if (o.audio_a.empty() || o.audio_b.empty()) return "";
  // A stereo file that holds both people is one file: its own mix, not its channels twice.
  if (o.audio_a.path == o.audio_b.path) {
    const Audio both = resample_audio(read_audio(o.audio_a.path), 16000);
    const std::string path = dir + "/mix.wav";
    write_wav(path, both);
    return path;
  }
  Audio a = resample_audio(read_audio(o.audio_a), 16000),
        b = resample_audio(read_audio(o.audio_b), 16000);
  Audio mix;
  mix.samples.resize(std::max(a.samples.size(), b.samples.size()));
  for (size_t i = 0; i < mix.samples.size(); ++i) {
    float x = (i < a.samples.size() ? a.samples[i] : 0) + (i < b.samples.size() ? b.samples[i] : 0);
    mix.samples[i] = std::clamp(0.5f * x, -1.0f, 1.0f);
  }
  std::string path = dir + "/mix.wav";
  write_wav(path, mix);
  return path;
}

// The camera: at three-quarters, on one side of the line between the two (the same side for
// the whole clip), aimed at their midpoint, far enough to frame their widest separation; the
// midpoint and the line are smoothed over 2 s.
struct CameraPath {
  std::vector<Vec3> mid, line;  // per frame, on the floor
  double distance = 3.8, fov = 40;
  Camera at(int f, int width, int height) const {
    Vec3 across = line[f].norm() > 1e-6 ? line[f].normalized() : Vec3::UnitX();
    Vec3 side(-across.z(), 0, across.x());
    Vec3 eye = mid[f] + distance * (0.82 * side + 0.38 * across);
    eye.y() = 1.7 + 0.12 * distance;
    return Camera(eye, mid[f] + Vec3(0, 0.7, 0), fov, width, height);
  }
};

CameraPath camera_path(const std::vector<Vec3> pos[2], const int J[2], int frames, double fps) {
  CameraPath c;
  c.mid.resize(frames), c.line.resize(frames);
  double widest = 0.5;
  for (int f = 0; f < frames; ++f) {
    Vec3 ra = pos[0][f * J[0]], rb = pos[1][f * J[1]];
    c.mid[f] = 0.5 * (ra + rb);
    c.mid[f].y() = 0;
    c.line[f] = Vec3(rb.x() - ra.x(), 0, rb.z() - ra.z());
    widest = std::max(widest, c.line[f].norm());
  }
  const int half_window = static_cast<int>(fps);
  c.mid = smooth(c.mid, half_window);
  c.line = smooth(c.line, half_window);
  c.distance = std::max(3.8, 1.3 * widest + 2.6);
  return c;
}

}  // namespace

void render_dyad_video(const std::string& path, const Motion& a, const Motion& b,
                       const VideoOptions& o) {
  const Motion* m[2] = {&a, &b};
  std::vector<Vec3> pos[2] = {world_positions(a), world_positions(b)};
  const int frames = std::min(a.frames, b.frames);
  const int J[2] = {a.joints(), b.joints()};
  const int head[2] = {sa::head_joint(a.skeleton), sa::head_joint(b.skeleton)};
  std::vector<Eigen::Quaterniond> rot[2] = {world_rotations(a), world_rotations(b)};
  Vec3 forward[2];
  for (int p = 0; p < 2; ++p) forward[p] = drawn_head_axis(m[p]->skeleton, o.head_axis);
  auto head_pose = [&](int p, int f) {
    const size_t at = static_cast<size_t>(f) * J[p] + head[p];
    Vec3 d = rot[p][at] * forward[p];
    d.y() = 0;
    return HeadPose{pos[p][at], d.norm() > 1e-6 ? d.normalized() : Vec3::UnitX()};
  };
  const CameraPath camera = camera_path(pos, J, frames, a.fps);
  const Skeleton skeletons[2] = {a.skeleton, b.skeleton};
  cv::Mat img(o.height, o.width, CV_8UC3);
  const cv::Rect inset(o.width - 250, o.height - 200, 240, 190);
  std::string tmp_dir = path + ".parts";
  std::filesystem::create_directories(tmp_dir);
  std::string audio = mix_audio(o, tmp_dir);
  write_atomic_with(path, [&](const std::string& tmp) {
    std::string out = tmp + ".mp4";
    std::string cmd = fmt::format(
        "ffmpeg -y -loglevel error -f rawvideo -pix_fmt bgr24 -s {}x{} -r {} -i - {} -c:v libx264 "
        "-pix_fmt yuv420p "
        "{} -shortest '{}'",
        o.width, o.height, a.fps, audio.empty() ? "" : "-i '" + audio + "'",
        audio.empty() ? "" : "-c:a aac", out);
    FILE* pipe = popen(cmd.c_str(), "w");
    if (!pipe) throw InputError("video: cannot start ffmpeg");
    for (int f = 0; f < frames; ++f) {
      const Vec3& mid = camera.mid[f];
      const Camera cam = camera.at(f, o.width, o.height);
      img.setTo(cv::Scalar(242, 244, 244));
      draw_floor(img, cam, mid);
      std::vector<Vec3> now[2];
      for (int p = 0; p < 2; ++p)
        now[p].assign(pos[p].begin() + f * J[p], pos[p].begin() + (f + 1) * J[p]);
      for (int p = 0; p < 2; ++p) draw_contact(img, cam, now[p][0], kColour[p]);
      // The farther person first, so the nearer one is drawn over them.
      int order[2] = {0, 1};
      if (cam.depth(now[0][0]) < cam.depth(now[1][0])) std::swap(order[0], order[1]);
      const HeadPose heads[2] = {head_pose(0, f), head_pose(1, f)};
      for (int p : order)
        draw_body(img, cam, now[p], m[p]->skeleton, heads[p], head[p], kColour[p]);
      draw_top(img, inset, now, skeletons, heads, mid, cam);
      cv::putText(img, fmt::format("{:.2f} s", f / a.fps), {14, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.8,
                  cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
      cv::putText(img, "A", {14, 62}, cv::FONT_HERSHEY_SIMPLEX, 0.8, kColour[0], 2, cv::LINE_AA);
      cv::putText(img, "B", {40, 62}, cv::FONT_HERSHEY_SIMPLEX, 0.8, kColour[1], 2, cv::LINE_AA);
      fwrite(img.data, 1, img.total() * img.elemSize(), pipe);
    }
    int rc = pclose(pipe);
    if (rc != 0 || !std::filesystem::exists(out))
      throw InputError(fmt::format("video: ffmpeg failed writing {}", path));
    std::filesystem::rename(out, tmp);
  });
  std::filesystem::remove_all(tmp_dir);
}

}  // namespace sa
