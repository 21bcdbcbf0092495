// The renderer's GL state (internal to sim/: only its .cpp files include this, it pulls in GL).
//
// Layout on the GPU: one vertex buffer with every shape of every part in its part frame (position,
// normal, shape index, part index, mask id), one index buffer, drawn with a single glDrawElements; the
// parts' poses X_WP live in a texture buffer (3 RGBA32F texels per part: the rows of the 3x4 matrix)
// that is the only thing uploaded per frame, and the shapes' colours in another (one texel per
// shape), uploaded again only when the world's appearance_version() changes. A rig of n cameras renders side
// by side into one framebuffer of (n size) x size pixels (RGBA8 colour, R32I mask, DEPTH_COMPONENT32F depth),
// read back with one glReadPixels per attachment.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Core>
#include <vector>

#include "sim/renderer.h"

namespace tudp::sim {

// a framebuffer with colour, mask and depth attachments
struct GlFramebuffer {
  GLuint fbo = 0, color = 0, mask = 0, depth = 0;
  int width = 0, height = 0;
};

// the world -> clip matrix of a camera: OpenCV intrinsics with window y = image row, so that
// glReadPixels' first row is the image's top row (front faces then wind clockwise in window space).
Eigen::Matrix4f view_projection(const CameraIntrinsics& K, const Pose& X_WC, double near_m, double far_m);

struct Renderer::Impl {
  RenderOptions options;
  std::unique_ptr<EglContext> egl;

  // shaders
  GLuint program = 0;
  GLint u_view_proj = -1, u_eye = -1, u_light = -1, u_ambient = -1, u_poses = -1, u_colors = -1;

  // the loaded world's geometry
  const World* world = nullptr;
  int parts = 0;
  GLuint vao = 0, vbo = 0, ibo = 0, pose_buffer = 0, pose_texture = 0, color_buffer = 0, color_texture = 0;
  GLsizei index_count = 0;
  std::vector<float> pose_rows;     // (parts x 12) the rows of X_WP
  std::vector<float> shape_colors;  // (shapes x 4) rgba, part by part, shape by shape
  std::uint64_t appearance_version = 0;

  GlFramebuffer fb;
  GLint max_renderbuffer = 0;  // GL_MAX_RENDERBUFFER_SIZE
  // readback staging, one row of the framebuffer after another
  std::vector<std::uint8_t> rgba;
  std::vector<float> depth_raw;
  std::vector<std::int32_t> mask_raw;

  // sim/renderer_gl.cpp
  void create_program();
  void upload_geometry(const World& world);
  void upload_poses(const World& world);
  void upload_colors(const World& world);
  void ensure_framebuffer(int width, int height);
  void destroy_geometry();
  void destroy();
  // clears the whole framebuffer (colour, mask 0, depth 1)
  void clear();
  // draws the loaded world through one camera into the viewport (x, 0, size, size)
  void draw(const Eigen::Matrix4f& view_proj, const Vec3& eye_W, int x, int size);
};

}  // namespace tudp::sim
