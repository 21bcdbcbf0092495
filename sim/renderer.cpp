// The renderer's frame loop: poses up, one draw per camera into a strip of viewports, one readback
// per attachment, then per camera the RGB, linear depth, mask and point cloud.
#include "sim/renderer.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "sim/error.h"
#include "sim/renderer_impl.h"
#include "sim/world.h"

namespace tudp::sim {
namespace {

// metric depth along the optical axis from a window depth d in [0, 1] (ENVIRONMENT.md's formula)
void linearize_depth(const float* d, int count, double near_m, double far_m, float* z) {
  const auto n = static_cast<float>(near_m), f = static_cast<float>(far_m);
  const float two_nf = 2 * n * f, sum = f + n, diff = f - n;
  for (int i = 0; i < count; ++i) z[i] = two_nf / (sum - (2 * d[i] - 1) * diff);
}

}  // namespace

Renderer::Renderer(const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  if (!(options.ambient >= 0 && options.ambient <= 1)) {
    throw InputError("renderer ambient share " + std::to_string(options.ambient) + " is outside [0, 1]");
  }
  if (!(options.light_toward_W.norm() > 0)) throw InputError("renderer light direction is zero");
  impl_->options = options;
  // llvmpipe reads its thread count when EGL initializes its display
  if (options.llvmpipe_threads >= 0)
    setenv("LP_NUM_THREADS", std::to_string(options.llvmpipe_threads).c_str(), 0);
  impl_->egl = EglContext::create(options.egl);
  impl_->create_program();
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &impl_->max_renderbuffer);
}

Renderer::~Renderer() {
  if (!impl_ || !impl_->egl) return;
  impl_->egl->make_current();
  impl_->destroy();
}

const EglInfo& Renderer::egl_info() const {
  return impl_->egl->info();
}
const RenderOptions& Renderer::options() const {
  return impl_->options;
}
size_t Renderer::triangle_count() const {
  return static_cast<size_t>(impl_->index_count) / 3;
}

void Renderer::load(const World& world) {
  impl_->egl->make_current();
  impl_->upload_geometry(world);
}

namespace {

// what one pass read back: the cameras' images side by side, rows top first, `stride` pixels apart
struct Strip {
  const std::uint8_t* rgba;
  const std::int32_t* mask;
  const float* depth;
  size_t stride;
};

// camera k's images (s x s) out of the strip, into its frame: colour, mask, linear depth, points
void copy_from_strip(const Strip& strip, int k, int s, const RenderOutputs& outputs, CameraFrame& f) {
  const size_t stride = strip.stride;
  const size_t pixels = static_cast<size_t>(s) * static_cast<size_t>(s);
  const bool want_depth = outputs.depth || outputs.points;
  const size_t x0 = static_cast<size_t>(k) * static_cast<size_t>(s);
  if (outputs.rgb) {
    f.rgb.resize(3 * pixels);
    for (int v = 0; v < s; ++v) {
      const std::uint8_t* src = strip.rgba + 4 * (static_cast<size_t>(v) * stride + x0);
      std::uint8_t* dst = f.rgb.data() + 3 * static_cast<size_t>(v) * static_cast<size_t>(s);
      for (int u = 0; u < s; ++u) {
        dst[3 * u + 0] = src[4 * u + 0];
        dst[3 * u + 1] = src[4 * u + 1];
        dst[3 * u + 2] = src[4 * u + 2];
      }
    }
  }
  if (outputs.mask) {
    f.mask.resize(pixels);
    for (int v = 0; v < s; ++v) {
      std::memcpy(f.mask.data() + static_cast<size_t>(v) * static_cast<size_t>(s),
                  strip.mask + static_cast<size_t>(v) * stride + x0,
                  static_cast<size_t>(s) * sizeof(std::int32_t));
    }
  }
  if (want_depth) {
    f.depth.resize(pixels);
    for (int v = 0; v < s; ++v) {
      linearize_depth(strip.depth + static_cast<size_t>(v) * stride + x0, s, f.near_m, f.far_m,
                      f.depth.data() + static_cast<size_t>(v) * static_cast<size_t>(s));
    }
  }
  if (outputs.points) depth_to_points(f.K, f.X_WC, f.depth, f.points_W);
}

}  // namespace

void Renderer::render(const World& world, const CameraRig& rig, std::vector<CameraFrame>& frames,
                      const RenderOutputs& outputs) {
  Impl& I = *impl_;
  TUDP_DEMAND(I.world == &world && I.parts == world.num_parts(),
              "Renderer::render: call load(world) after building the world and after adding parts to it");
  if (rig.size < kMinImageSize || rig.size > kMaxImageSize) {
    throw InputError("image size " + std::to_string(rig.size) + " px is outside [" +
                     std::to_string(kMinImageSize) + ", " + std::to_string(kMaxImageSize) + "]");
  }
  const int s = rig.size;
  const int n = static_cast<int>(rig.cameras.size());
  frames.resize(rig.cameras.size());
  if (n == 0) return;
  I.egl->make_current();
  I.upload_poses(world);
  if (world.appearance_version() != I.appearance_version) I.upload_colors(world);
  // as many cameras per pass as the largest renderbuffer holds side by side
  const int per_pass = std::clamp(I.max_renderbuffer / s, 1, n);
  const bool want_depth = outputs.depth || outputs.points;
  for (int first = 0; first < n; first += per_pass) {
    const int count = std::min(per_pass, n - first);
    I.ensure_framebuffer(per_pass * s, s);
    I.clear();
    // draw every camera of the pass into its own viewport
    for (int k = 0; k < count; ++k) {
      const CameraSpec& cam = rig.cameras[static_cast<size_t>(first + k)];
      CameraFrame& f = frames[static_cast<size_t>(first + k)];
      f.camera = cam.name;
      f.size = s;
      f.K = camera_intrinsics(cam, s);
      f.X_WC = camera_pose(world, cam);
      f.near_m = cam.near_m;
      f.far_m = cam.far_m;
      I.draw(view_projection(f.K, f.X_WC, cam.near_m, cam.far_m), f.X_WC.translation(), k * s, s);
    }
    // one readback per attachment for the whole strip
    const int width = count * s;
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ROW_LENGTH, I.fb.width);
    if (outputs.rgb) {
      glReadBuffer(GL_COLOR_ATTACHMENT0);
      glReadPixels(0, 0, width, s, GL_RGBA, GL_UNSIGNED_BYTE, I.rgba.data());
    }
    if (outputs.mask) {
      glReadBuffer(GL_COLOR_ATTACHMENT1);
      glReadPixels(0, 0, width, s, GL_RED_INTEGER, GL_INT, I.mask_raw.data());
    }
    if (want_depth) glReadPixels(0, 0, width, s, GL_DEPTH_COMPONENT, GL_FLOAT, I.depth_raw.data());
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    // split the strip into the cameras' images (its rows are already top first)
    const auto stride = static_cast<size_t>(I.fb.width);
    const Strip strip{I.rgba.data(), I.mask_raw.data(), I.depth_raw.data(), stride};
    for (int k = 0; k < count; ++k)
      copy_from_strip(strip, k, s, outputs, frames[static_cast<size_t>(first + k)]);
  }
  TUDP_DEMAND(glGetError() == GL_NO_ERROR, "rendering raised a GL error");
}

}  // namespace tudp::sim
