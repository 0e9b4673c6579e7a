#include "agent/pose_image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sa::agent {
namespace {

const cv::Scalar kColour[2] = {cv::Scalar(200, 110, 30), cv::Scalar(30, 140, 240)};  // BGR

std::string encode(const cv::Mat& image) {
  std::vector<uchar> png;
  cv::imencode(".png", image, png);
  return std::string(png.begin(), png.end());
}

}  // namespace

std::string render_pose_png(const Motion& a, const Motion& b, int frame, int width, int height) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const Motion* m[2] = {&a, &b};
  std::vector<Eigen::Vector3d> pos[2];
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (int p = 0; p < 2; ++p) {
    pos[p] = world_positions(slice_motion(*m[p], std::clamp(frame, 0, m[p]->frames - 1), 1));
    for (const auto& q : pos[p]) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), 1.0}) * 1.15;
  const int half = width / 2;
  const double scale = std::min(half, height) / extent;
  auto front = [&](const Eigen::Vector3d& q) {
    return cv::Point(static_cast<int>(half / 2 + (q.x() - centre.x()) * scale),
                     static_cast<int>(height / 2 - (q.y() - centre.y()) * scale));
  };
  auto top = [&](const Eigen::Vector3d& q) {
    return cv::Point(static_cast<int>(half + half / 2 + (q.x() - centre.x()) * scale),
                     static_cast<int>(height / 2 + (q.z() - centre.z()) * scale));
  };
  for (int p = 0; p < 2; ++p) {
    for (int j = 1; j < m[p]->skeleton.size(); ++j) {
      int parent = m[p]->skeleton.parents[j];
      if (parent < 0) continue;
      cv::line(image, front(pos[p][parent]), front(pos[p][j]), kColour[p], 3, cv::LINE_AA);
      cv::line(image, top(pos[p][parent]), top(pos[p][j]), kColour[p], 2, cv::LINE_AA);
    }
  }
  cv::line(image, {half, 0}, {half, height}, cv::Scalar(180, 180, 180), 1);
  cv::putText(image, "front", {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(80, 80, 80));
  cv::putText(image, "top", {half + 8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(80, 80, 80));
  return encode(image);
}

std::string render_layout_png(const TopView& a, const TopView& b, int size) {
  cv::Mat image(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  const TopView t[2] = {a, b};
  const double cu = 0.5 * (a.u + b.u), cv_ = 0.5 * (a.v + b.v);
  const double scale = size / std::max(3.0, 2.5 * std::hypot(a.u - b.u, a.v - b.v));
  auto at = [&](double u, double v) {
    return cv::Point(static_cast<int>(size / 2 + (u - cu) * scale),
                     static_cast<int>(size / 2 - (v - cv_) * scale));
  };
  for (int m = -3; m <= 3; ++m) {  // a 1 m grid
    cv::line(image, at(cu + m, cv_ - 3), at(cu + m, cv_ + 3), cv::Scalar(235, 235, 235), 1);
    cv::line(image, at(cu - 3, cv_ + m), at(cu + 3, cv_ + m), cv::Scalar(235, 235, 235), 1);
  }
  for (int p = 0; p < 2; ++p) {
    cv::Point c = at(t[p].u, t[p].v);
    cv::circle(image, c, static_cast<int>(0.2 * scale), kColour[p], -1, cv::LINE_AA);
    cv::arrowedLine(image, c,
                    at(t[p].u + 0.5 * std::cos(t[p].alpha), t[p].v + 0.5 * std::sin(t[p].alpha)),
                    kColour[p], 3, cv::LINE_AA, 0, 0.3);
    cv::putText(image, p ? "B" : "A", c + cv::Point(-6, 6), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                cv::Scalar(255, 255, 255), 2);
  }
  cv::putText(image, "1 m grid, seen from above", {8, size - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(90, 90, 90));
  return encode(image);
}

}  // namespace sa::agent
