#include "sim/bench_render.h"

#include <chrono>
#include <cstdlib>

#include "sim/demo_scene.h"
#include "sim/error.h"
#include "sim/renderer_impl.h"
#include "sim/world.h"

namespace tudp::sim {
namespace {

using Clock = std::chrono::steady_clock;

// calls `once` until `seconds` have passed; returns calls per second
template <typename F>
double rate(double seconds, F&& once) {
  const auto t0 = Clock::now();
  int n = 0;
  double elapsed = 0;
  do {
    once();
    ++n;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < seconds);
  return n / elapsed;
}

}  // namespace

RenderBenchResult bench_render(const RenderBenchOptions& options) {
  const auto robot = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(options.urdf));
  const TableConfig table;
  World world(PhysicsConfig{}, table, robot);
  add_demo_objects(world, table, options.objects);

  RenderOptions ro;
  ro.egl = options.egl;
  Renderer renderer(ro);
  renderer.load(world);
  const CameraRig rig128 = make_camera_rig(default_camera_names(), 128);
  const CameraRig rig256 = make_camera_rig(default_camera_names(), 256);
  std::vector<CameraFrame> frames;

  // the raw frame: the front camera, clear + draw + two glReadPixels into the staging buffers
  Renderer::Impl& I = renderer.impl();
  auto raw_rate = [&](int size) {
    const CameraSpec front = rig_camera("front");
    const CameraIntrinsics K = camera_intrinsics(front, size);
    const Eigen::Matrix4f vp = view_projection(K, front.X_PC, front.near_m, front.far_m);
    I.upload_poses(world);
    I.ensure_framebuffer(size, size);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    return rate(options.seconds_per_round, [&] {
      I.clear();
      I.draw(vp, front.X_PC.translation(), 0, size);
      glReadPixels(0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, I.rgba.data());
      glReadPixels(0, 0, size, size, GL_DEPTH_COMPONENT, GL_FLOAT, I.depth_raw.data());
    });
  };
  auto set_rate = [&](const CameraRig& rig) {
    return rate(options.seconds_per_round, [&] { renderer.render(world, rig, frames); });
  };

  // warm up (shader compilation, first allocations), then alternate
  renderer.render(world, rig128, frames);
  raw_rate(128);
  RenderBenchResult r;
  for (int round = 0; round < options.rounds; ++round) {
    r.sets_per_s_128 = std::max(r.sets_per_s_128, set_rate(rig128));
    r.frames_per_s_raw_128 = std::max(r.frames_per_s_raw_128, raw_rate(128));
    r.sets_per_s_256 = std::max(r.sets_per_s_256, set_rate(rig256));
    r.frames_per_s_raw_256 = std::max(r.frames_per_s_raw_256, raw_rate(256));
  }
  TUDP_DEMAND(glGetError() == GL_NO_ERROR, "the rendering benchmark raised a GL error");
  r.set_vs_4_raw_128 = r.frames_per_s_raw_128 > 0 ? r.sets_per_s_128 / (r.frames_per_s_raw_128 / 4) : 0;
  r.parts = world.num_parts();
  r.triangles = renderer.triangle_count();
  r.gl_renderer = renderer.egl_info().gl_renderer;
  r.gl_version = renderer.egl_info().gl_version;
  r.egl_platform = renderer.egl_info().platform;
  const char* lp = std::getenv("LP_NUM_THREADS");
  r.lp_num_threads = lp ? lp : "";
  return r;
}

}  // namespace tudp::sim
