// The files `tudp-bench render` writes per camera, into a folder given by the caller:
//   <cam>_rgb.png     8-bit RGB, top row first
//   <cam>_depth.png   16-bit grey, millimetres along the optical axis (rounded, capped at 65535);
//                     0 where nothing was hit
//   <cam>_mask.png    8-bit RGB, each object id in its own colour (mask_color), background black
//   <cam>_camera.json intrinsics, extrinsics X_WC, size, near/far, the conventions, and the legend
//                     of object ids (name and mask colour of every part)
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>

#include "sim/renderer.h"
#include "sim/world.h"

namespace tudp::tools {

// a colour per object id, distinct for neighbouring ids (golden-ratio hues); id 0 is black
std::array<std::uint8_t, 3> mask_color(std::int32_t id);

// Writes the four files of `frame` into `dir`. Throws InputError naming the file that could not be
// written.
void write_camera_files(const std::filesystem::path& dir, const sim::CameraSpec& camera,
                        const sim::CameraFrame& frame, const sim::World& world);

}  // namespace tudp::tools
