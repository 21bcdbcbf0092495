// The offscreen RGB-D renderer: OpenGL 4.5 core over a headless EglContext (sim/egl_context.h),
// drawing every part of a World into a framebuffer object, never a window. Mesa's llvmpipe is the
// default; a machine whose EGL device is a GPU uses it with no change.
//
// Call order: construct (one Renderer, and so one GL context, per thread of rendering), load(world)
// once the world is built (and again after adding bodies or articulations: it uploads every part's
// tessellated geometry once), then render(world, rig, frames) any number of times; each call only
// uploads the parts' current poses, and the shapes' colours when World::set_part_color changed them.
// The world must outlive its use here; load() keeps its address.
//
// What a frame holds (frames and cameras in sim/camera.h: OpenCV axes, top row first):
//  - rgb: uint8 (size x size x 3), lit by one directional light plus ambient, each shape in its colour.
//  - depth: float (size x size), metres along the optical axis; far_m where nothing was hit.
//  - mask: int32 (size x size), the ObjectId of the part each pixel shows (world.part(p).id; robot
//    links, the table and the floor have their own); 0 where nothing was hit.
//  - points_W: float (size x size x 3), the world point of every pixel's depth through its centre
//    (nothing-hit pixels sit on the far plane).
//  - K and X_WC: the intrinsics and the camera-to-world extrinsics the frame was rendered with.
// The same state rendered twice gives identical bytes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "sim/egl_context.h"
#include "sim/pose.h"
#include "sim/shape.h"
#include "sim/tessellate.h"

namespace tudp::sim {

class World;

struct RenderOptions {
  EglOptions egl;
  TessellationOptions tessellation;
  Rgba background{0.0F, 0.0F, 0.0F, 1.0F};
  // the directional light: the direction towards the light (W), and the ambient share of the colour
  Vec3 light_toward_W = Vec3(0.35, 0.25, 1.0);
  float ambient = 0.35F;
  // skip triangles seen from behind (every Shape winds counter-clockwise seen from outside)
  bool cull_back_faces = true;
  // Mesa's llvmpipe rasterizer threads (LP_NUM_THREADS), set when the environment does not set it;
  // -1 leaves Mesa's default (one per core). 0 rasterizes in the calling thread: on the shared 2-core
  // machine it rendered as many four-camera sets per second as the default's 2 threads (each led in
  // some runs, 0.7x-1.4x), on one core instead of two, and it is what worker processes (one per core)
  // need. Takes effect only when this is the process's first EGL display; GPU drivers ignore it.
  // (It is set with setenv: construct the first Renderer before starting threads that read the
  // environment.)
  int llvmpipe_threads = 0;
};

// what a render() call computes (points come with depth); a frame keeps what it held for the rest
struct RenderOutputs {
  bool rgb = true;
  bool depth = true;
  bool mask = true;
  bool points = true;
};

// One camera's image set of one frame. Buffers are reused by the next render() into the same frame.
struct CameraFrame {
  std::string camera;  // the CameraSpec's name
  int size = 0;        // width = height (px)
  CameraIntrinsics K;
  Pose X_WC = Pose::Identity();
  double near_m = 0, far_m = 0;
  std::vector<std::uint8_t> rgb;   // (size x size x 3)
  std::vector<float> depth;        // (size x size) m
  std::vector<std::int32_t> mask;  // (size x size) ObjectId values
  std::vector<float> points_W;     // (size x size x 3) m, world frame

  // the offset of pixel (u, v) = (column, row) in depth and mask; times 3 for rgb and points_W
  size_t index(int u, int v) const {
    return static_cast<size_t>(v) * static_cast<size_t>(size) + static_cast<size_t>(u);
  }
};

class Renderer {
 public:
  // Creates the GL context (current on the calling thread) and the shaders. Throws InputError from
  // EglContext::create when no headless context can be made (what was tried, which packages fix it).
  explicit Renderer(const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const EglInfo& egl_info() const;
  const RenderOptions& options() const;

  // Tessellates and uploads every part of `world` (GPU buffers kept until the next load).
  void load(const World& world);
  // Renders every camera of `rig` of the loaded world in its current state; `frames` gets one entry
  // per camera, in rig order. TUDP_DEMANDs that `world` is the loaded one with the same parts.
  void render(const World& world, const CameraRig& rig, std::vector<CameraFrame>& frames,
              const RenderOutputs& outputs = {});

  // the number of triangles drawn per camera (after load)
  size_t triangle_count() const;

  // the GL state, for sim/'s own benchmarks (sim/renderer_impl.h)
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tudp::sim
