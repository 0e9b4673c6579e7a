#include "infer/video.h"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/fs_util.h"
#include "data/audio_io.h"

namespace sa {
namespace {

struct View {
  int x0, width, height;
  double cx, cy, scale;  // world units of the panel centre, pixels per metre
  bool top;              // top view: x right, -z up; front view: x right, y up
  cv::Point project(const Eigen::Vector3d& p) const {
    double u = p.x(), v = top ? -p.z() : p.y();
    return {x0 + width / 2 + static_cast<int>((u - cx) * scale),
            height / 2 - static_cast<int>((v - cy) * scale)};
  }
};

void draw_person(cv::Mat& img, const View& view, const std::vector<Eigen::Vector3d>& pos,
                 const Skeleton& s, const cv::Scalar& color) {
  for (int j = 1; j < s.size(); ++j) {
    cv::line(img, view.project(pos[j]), view.project(pos[s.parents[j]]), color, 3, cv::LINE_AA);
  }
  for (const auto& p : pos) cv::circle(img, view.project(p), 3, color, -1, cv::LINE_AA);
}

std::string mix_audio(const VideoOptions& o, const std::string& dir) {
  if (o.audio_a.empty() || o.audio_b.empty()) return "";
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

}  // namespace

void render_dyad_video(const std::string& path, const Motion& a, const Motion& b,
                       const VideoOptions& o) {
  auto pa = world_positions(a), pb = world_positions(b);
  const int J = a.joints(), frames = std::min(a.frames, b.frames);
  // The camera follows the pair's midpoint at a fixed scale: 3 m across the panel height.
  const int half = o.width / 2;
  const double scale = std::min(half, o.height) / 3.0;
  View front{0, half, o.height, 0, 0.9, scale, false};
  View top{half, half, o.height, 0, 0, scale, true};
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
    cv::Mat img(o.height, o.width, CV_8UC3);
    for (int f = 0; f < frames; ++f) {
      img.setTo(cv::Scalar(250, 250, 250));
      cv::line(img, {half, 0}, {half, o.height}, cv::Scalar(180, 180, 180), 1);
      std::vector<Eigen::Vector3d> fa(pa.begin() + f * J, pa.begin() + (f + 1) * J),
          fb(pb.begin() + f * J, pb.begin() + (f + 1) * J);
      Eigen::Vector3d mid = 0.5 * (fa[0] + fb[0]);
      front.cx = mid.x();
      top.cx = mid.x(), top.cy = -mid.z();
      for (const View* v : {&front, &top}) {
        draw_person(img, *v, fa, a.skeleton, cv::Scalar(200, 110, 30));
        draw_person(img, *v, fb, b.skeleton, cv::Scalar(60, 160, 60));
      }
      cv::putText(img, fmt::format("front   {:.2f} s", f / a.fps), {12, 26},
                  cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(40, 40, 40), 1);
      cv::putText(img, "top (A blue, B green)", {half + 12, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.7,
                  cv::Scalar(40, 40, 40), 1);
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
