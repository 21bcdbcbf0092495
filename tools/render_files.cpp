#include "tools/render_files.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/error.h"
#include "sim/files.h"

namespace tudp::tools {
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

nlohmann::json pose_json(const sim::Pose& X) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({X(r, 0), X(r, 1), X(r, 2), X(r, 3)});
  const auto q = sim::quat_to_xyzw(sim::Quat(X.linear()));
  return {{"matrix", rows},
          {"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_xyzw", {q[0], q[1], q[2], q[3]}}};
}

}  // namespace

std::array<std::uint8_t, 3> mask_color(std::int32_t id) {
  if (id == 0) return {0, 0, 0};
  // hue by the golden ratio, value alternating so that neighbours differ in brightness too
  const double h = std::fmod(0.1 + 0.61803398875 * id, 1.0) * 6.0;
  const double s = 0.85, v = (id % 2) ? 0.95 : 0.70;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i % 6) {
    case 0:
      r = v, g = t, b = p;
      break;
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    default:
      r = v, g = p, b = q;
      break;
  }
  auto byte = [](double c) { return static_cast<std::uint8_t>(std::lround(255 * c)); };
  return {byte(r), byte(g), byte(b)};
}

void write_camera_files(const std::filesystem::path& dir, const sim::CameraSpec& camera,
                        const sim::CameraFrame& f, const sim::World& world) {
  const int s = f.size;
  const std::string base = (dir / f.camera).string();
  // RGB: OpenCV writes BGR
  cv::Mat bgr(s, s, CV_8UC3);
  for (int v = 0; v < s; ++v) {
    for (int u = 0; u < s; ++u) {
      const size_t i = 3 * f.index(u, v);
      bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(f.rgb[i + 2], f.rgb[i + 1], f.rgb[i]);
    }
  }
  write_png(base + "_rgb.png", bgr);
  // depth in millimetres, 0 where the mask is background
  cv::Mat depth(s, s, CV_16UC1);
  cv::Mat mask(s, s, CV_8UC3);
  for (int v = 0; v < s; ++v) {
    for (int u = 0; u < s; ++u) {
      const size_t i = f.index(u, v);
      const double mm = f.mask[i] == 0 ? 0.0 : std::min(65535.0, std::round(1000.0 * f.depth[i]));
      depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(mm);
      const auto c = mask_color(f.mask[i]);
      mask.at<cv::Vec3b>(v, u) = cv::Vec3b(c[2], c[1], c[0]);
    }
  }
  write_png(base + "_depth.png", depth);
  write_png(base + "_mask.png", mask);
  // the camera's geometry and the mask legend
  nlohmann::json legend = nlohmann::json::array();
  for (int p = 0; p < world.num_parts(); ++p) {
    const sim::PartInfo& part = world.part(sim::PartId{p});
    const auto c = mask_color(part.id.value);
    legend.push_back({{"id", part.id.value}, {"name", part.name}, {"mask_rgb", {c[0], c[1], c[2]}}});
  }
  nlohmann::json j = {
      {"camera", f.camera},
      {"width", s},
      {"height", s},
      {"fov_y_deg", camera.fov_y_deg},
      {"near_m", f.near_m},
      {"far_m", f.far_m},
      {"intrinsics",
       {{"fx", f.K.fx},
        {"fy", f.K.fy},
        {"cx", f.K.cx},
        {"cy", f.K.cy},
        {"K", {{f.K.fx, 0.0, f.K.cx}, {0.0, f.K.fy, f.K.cy}, {0.0, 0.0, 1.0}}}}},
      {"X_WC", pose_json(f.X_WC)},
      {"attached_to_link", camera.link.empty() ? nlohmann::json(nullptr) : nlohmann::json(camera.link)},
      {"convention",
       {{"camera_frame",
         "OpenCV: x right, y down, z forward along the optical axis; X_WC maps camera to world"},
        {"pixels", "pixel (u, v) is column u, row v, top row first; its centre is at (u + 0.5, v + 0.5)"},
        {"projection", "u = fx x / z + cx, v = fy y / z + cy"},
        {"depth_png", "uint16 millimetres along the optical axis, 0 where nothing was hit"},
        {"mask_png", "each object id in its colour (see ids), background 0 black"},
        {"quaternion", "xyzw"}}},
      {"ids", legend},
  };
  if (!camera.link.empty()) j["X_LC"] = pose_json(camera.X_PC);
  const std::string json_path = base + "_camera.json";
  write_file_atomic(json_path, j.dump(2) + "\n");
}

}  // namespace tudp::tools
