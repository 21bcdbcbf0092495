#include "tasks/image_io.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/error.h"

namespace tudp::tasks {
namespace {

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw InputError("cannot write '" + path.string() + "': " + e.what());
  }
  if (!ok) throw InputError("cannot write '" + path.string() + "'");
}

cv::Mat read_png(const std::filesystem::path& path, int size, int type, const char* what) {
  if (!std::filesystem::exists(path))
    throw InputError("missing " + std::string(what) + " image '" + path.string() + "'");
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (m.empty())
    throw InputError(std::string(what) + " image '" + path.string() + "' is unreadable or truncated");
  if (m.rows != size || m.cols != size) {
    throw InputError(std::string(what) + " image '" + path.string() + "' is " + std::to_string(m.cols) + "x" +
                     std::to_string(m.rows) + ", expected " + std::to_string(size) + "x" +
                     std::to_string(size));
  }
  if (m.type() != type)
    throw InputError(std::string(what) + " image '" + path.string() + "' has the wrong pixel type");
  return m;
}

}  // namespace

void write_rgb_png(const std::filesystem::path& path, int size, const std::vector<std::uint8_t>& rgb) {
  TUDP_DEMAND(rgb.size() == static_cast<size_t>(size * size * 3), "rgb buffer size");
  cv::Mat m(size, size, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  write_png(path, bgr);
}

void write_depth_png(const std::filesystem::path& path, int size, const std::vector<float>& depth_m,
                     double far_m) {
  TUDP_DEMAND(depth_m.size() == static_cast<size_t>(size * size), "depth buffer size");
  cv::Mat m(size, size, CV_16UC1);
  for (int i = 0; i < size * size; ++i)
    m.at<std::uint16_t>(i / size, i % size) = depth_to_stored_mm(depth_m[static_cast<size_t>(i)], far_m);
  write_png(path, m);
}

std::uint16_t depth_to_stored_mm(double d, double far_m) {
  // nothing hit (0): the renderer gives such pixels the far plane less a float's rounding
  // (4499.99x mm), which would round to the far plane itself
  double mm = std::isfinite(d) ? std::round(d * 1000.0) : 0.0;
  if (mm >= std::round(far_m * 1000.0)) mm = 0.0;
  return static_cast<std::uint16_t>(std::clamp(mm, 0.0, 65535.0));
}

void write_mask_png(const std::filesystem::path& path, int size, const std::vector<std::int32_t>& mask) {
  TUDP_DEMAND(mask.size() == static_cast<size_t>(size * size), "mask buffer size");
  cv::Mat m(size, size, CV_16UC1);
  for (int i = 0; i < size * size; ++i) {
    m.at<std::uint16_t>(i / size, i % size) =
        static_cast<std::uint16_t>(std::clamp<std::int32_t>(mask[static_cast<size_t>(i)], 0, 65535));
  }
  write_png(path, m);
}

std::vector<std::uint8_t> read_rgb_png(const std::filesystem::path& path, int size) {
  const cv::Mat bgr = read_png(path, size, CV_8UC3, "RGB");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return std::vector<std::uint8_t>(rgb.data, rgb.data + static_cast<size_t>(size * size * 3));
}

std::vector<float> read_depth_png(const std::filesystem::path& path, int size) {
  const cv::Mat m = read_png(path, size, CV_16UC1, "depth");
  std::vector<float> out(static_cast<size_t>(size * size));
  for (int i = 0; i < size * size; ++i)
    out[static_cast<size_t>(i)] = stored_mm_to_depth(m.at<std::uint16_t>(i / size, i % size));
  return out;
}

std::vector<std::int32_t> read_mask_png(const std::filesystem::path& path, int size) {
  const cv::Mat m = read_png(path, size, CV_16UC1, "mask");
  std::vector<std::int32_t> out(static_cast<size_t>(size * size));
  for (int i = 0; i < size * size; ++i) out[static_cast<size_t>(i)] = m.at<std::uint16_t>(i / size, i % size);
  return out;
}

}  // namespace tudp::tasks
