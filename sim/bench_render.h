// The rendering benchmark of `tudp-bench bench render`: a scene of task size (the Panda, the table
// and floor, `objects` coloured objects) rendered on one thread.
//  - a set: the four cameras of the multi-view setting (front, left_shoulder, right_shoulder, wrist),
//    each with RGB, depth, mask and point cloud, through Renderer::render (poses uploaded every set);
//  - a raw frame: one camera (front) with nothing around it: clear, one draw call, read back RGB and
//    depth, on the same GL objects, no conversion.
// Sets at 128 and 256 px and raw frames at 128 px are timed in alternating rounds (so they see the
// same machine noise); the best round of each is reported.
#pragma once

#include <filesystem>
#include <string>

#include "sim/egl_context.h"

namespace tudp::sim {

struct RenderBenchOptions {
  std::filesystem::path urdf;
  int objects = 10;
  double seconds_per_round = 0.5;  // timed wall time of each measurement in a round
  int rounds = 3;
  EglOptions egl;
};

struct RenderBenchResult {
  double sets_per_s_128 = 0;
  double sets_per_s_256 = 0;
  double frames_per_s_raw_128 = 0;
  double frames_per_s_raw_256 = 0;
  // sets_per_s_128 / (frames_per_s_raw_128 / 4): 1 = a set costs exactly four raw frames
  double set_vs_4_raw_128 = 0;
  int parts = 0;
  size_t triangles = 0;  // drawn per camera
  std::string gl_renderer;
  std::string gl_version;
  std::string egl_platform;
  std::string lp_num_threads;  // the LP_NUM_THREADS the process ran with ("" = Mesa's default)
};

// Throws InputError when no EGL context can be made or the URDF cannot be read.
RenderBenchResult bench_render(const RenderBenchOptions& options);

}  // namespace tudp::sim
