#include "train/training_curve.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/fs_util.h"

namespace sa {

void draw_training_curve(const std::string& path, const std::vector<CurvePoint>& loss,
                         const std::vector<CurvePoint>& val) {
  const int W = 900, H = 520, left = 80, right = 30, top = 40, bottom = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double x0 = 0, x1 = 1, y0 = 1e30, y1 = -1e30;
  for (const auto* series : {&loss, &val}) {
    for (const auto& p : *series) {
      if (!(p.value > 0) || !std::isfinite(p.value)) continue;
      x1 = std::max(x1, p.step);
      y0 = std::min(y0, std::log10(p.value));
      y1 = std::max(y1, std::log10(p.value));
    }
  }
  if (y0 > y1) y0 = -1, y1 = 0;
  if (y1 - y0 < 0.1) y0 -= 0.05, y1 += 0.05;
  auto px = [&](double step, double value) {
    double fx = (step - x0) / (x1 - x0), fy = (std::log10(value) - y0) / (y1 - y0);
    return cv::Point(left + static_cast<int>(fx * (W - left - right)),
                     H - bottom - static_cast<int>(fy * (H - top - bottom)));
  };
  const cv::Scalar grey(200, 200, 200), black(40, 40, 40);
  for (int i = 0; i <= 4; ++i) {
    double ly = y0 + (y1 - y0) * i / 4;
    cv::Point a = px(x0, std::pow(10, ly)), b = px(x1, std::pow(10, ly));
    cv::line(img, a, b, grey, 1);
    cv::putText(img, fmt::format("{:.3g}", std::pow(10, ly)), {4, a.y + 4},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1);
  }
  for (int i = 0; i <= 5; ++i) {
    double sx = x0 + (x1 - x0) * i / 5;
    cv::Point a = px(sx, std::pow(10, y0));
    cv::putText(img, fmt::format("{:.0f}", sx), {a.x - 12, H - bottom + 20},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1);
  }
  cv::rectangle(img, {left, top}, {W - right, H - bottom}, black, 1);
  auto plot = [&](const std::vector<CurvePoint>& s, const cv::Scalar& color) {
    std::vector<cv::Point> pts;
    for (const auto& p : s) {
      if (p.value > 0 && std::isfinite(p.value)) pts.push_back(px(p.step, p.value));
    }
    if (pts.size() > 1) cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
    for (const auto& q : pts) {
      if (pts.size() == 1) cv::circle(img, q, 3, color, -1);
    }
  };
  plot(loss, cv::Scalar(200, 100, 30));
  plot(val, cv::Scalar(30, 30, 220));
  cv::putText(img, "training loss (blue), validation loss (red); step", {left, H - 15},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1);
  cv::putText(img, "epsilon MSE, log scale", {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1);
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  write_file_atomic(path, std::string(png.begin(), png.end()));
}

}  // namespace sa
