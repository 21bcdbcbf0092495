// Camera images on disk, as the dataset stores them (PNG through OpenCV):
//  - RGB: 8-bit, 3 channels, top row first.
//  - depth: 16-bit grey, millimetres along the optical axis (rounded; 0 = nothing hit or beyond
//    65.535 m). Round trips to 1 mm.
//  - mask: 16-bit grey, the object id of every pixel (0 = background). Round trips exactly.
// Writers throw InputError naming the file; readers throw InputError naming the file and what is
// wrong (missing, unreadable or truncated, wrong size, wrong type).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace tudp::tasks {

void write_rgb_png(const std::filesystem::path& path, int size, const std::vector<std::uint8_t>& rgb);
void write_depth_png(const std::filesystem::path& path, int size, const std::vector<float>& depth_m,
                     double far_m);
void write_mask_png(const std::filesystem::path& path, int size, const std::vector<std::int32_t>& mask);

// A depth as the dataset stores it: whole millimetres, 0 where nothing was hit (the renderer gives such
// pixels the far plane less a float's rounding) or beyond 65.535 m; and the metres read_depth_png gives
// back for it. Evaluation passes live depth through both (eval/observations.h), so that a policy sees
// in rollouts the millimetre steps it was trained on.
std::uint16_t depth_to_stored_mm(double depth_m, double far_m);
inline float stored_mm_to_depth(std::uint16_t mm) {
  return mm / 1000.0F;
}
// What a policy is shown for a stored depth (m): itself, and the far plane where nothing was hit (0),
// as the renderer gives such pixels; training and rollouts both read depth through this
inline float observed_depth(float stored_m, double far_m) {
  return stored_m > 0.0F ? stored_m : static_cast<float>(far_m);
}

std::vector<std::uint8_t> read_rgb_png(const std::filesystem::path& path, int size);
std::vector<float> read_depth_png(const std::filesystem::path& path, int size);  // metres
std::vector<std::int32_t> read_mask_png(const std::filesystem::path& path, int size);

}  // namespace tudp::tasks
