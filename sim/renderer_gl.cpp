// The renderer's GL objects: shaders, the world's geometry, the pose texture and the framebuffer.
#include <algorithm>
#include <string>

#include "sim/error.h"
#include "sim/renderer_impl.h"
#include "sim/world.h"

namespace tudp::sim {
namespace {

// part-frame geometry, placed by the part's pose row texels; normals go to W the same way; the
// colour is the shape's texel
const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in int a_shape;
layout(location = 3) in int a_part;
layout(location = 4) in int a_id;
uniform samplerBuffer u_poses;
uniform samplerBuffer u_colors;
uniform mat4 u_view_proj;
out vec3 v_position_W;
out vec3 v_normal_W;
out vec4 v_color;
flat out int v_id;
void main() {
  vec4 r0 = texelFetch(u_poses, 3 * a_part);
  vec4 r1 = texelFetch(u_poses, 3 * a_part + 1);
  vec4 r2 = texelFetch(u_poses, 3 * a_part + 2);
  vec4 p = vec4(a_position, 1.0);
  vec4 n = vec4(a_normal, 0.0);
  v_position_W = vec3(dot(r0, p), dot(r1, p), dot(r2, p));
  v_normal_W = vec3(dot(r0, n), dot(r1, n), dot(r2, n));
  v_color = texelFetch(u_colors, a_shape);
  v_id = a_id;
  gl_Position = u_view_proj * vec4(v_position_W, 1.0);
}
)";

// directional plus ambient light, lit from whichever side faces the camera
const char* kFragmentShader = R"(#version 330 core
in vec3 v_position_W;
in vec3 v_normal_W;
in vec4 v_color;
flat in int v_id;
uniform vec3 u_eye;
uniform vec3 u_light;
uniform float u_ambient;
layout(location = 0) out vec4 f_color;
layout(location = 1) out int f_id;
void main() {
  vec3 n = normalize(v_normal_W);
  if (dot(n, u_eye - v_position_W) < 0.0) n = -n;
  float diffuse = max(dot(n, u_light), 0.0);
  f_color = vec4(v_color.rgb * (u_ambient + (1.0 - u_ambient) * diffuse), 1.0);
  f_id = v_id;
}
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof(log), nullptr, log);
    TUDP_DEMAND(false, std::string("renderer shader does not compile: ") + log);
  }
  return s;
}

struct Vertex {
  float position[3];
  float normal[3];
  std::int32_t shape;
  std::int32_t part;
  std::int32_t id;
};

// a texture buffer of RGBA32F texels over a buffer of `floats` floats, on texture unit `unit`
void make_texture_buffer(GLuint& buffer, GLuint& texture, size_t floats, GLenum unit) {
  glGenBuffers(1, &buffer);
  glBindBuffer(GL_TEXTURE_BUFFER, buffer);
  glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(std::max<size_t>(floats, 4) * sizeof(float)),
               nullptr, GL_DYNAMIC_DRAW);
  glGenTextures(1, &texture);
  glActiveTexture(unit);
  glBindTexture(GL_TEXTURE_BUFFER, texture);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, buffer);
}

}  // namespace

Eigen::Matrix4f view_projection(const CameraIntrinsics& K, const Pose& X_WC, double near_m, double far_m) {
  const double n = near_m, f = far_m, w = K.width, h = K.height;
  // OpenCV camera -> clip: window (x, y) = (fx x / z + cx, fy y / z + cy), depth 0 at near, 1 at far
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2 * K.fx / w;
  P(0, 2) = 2 * K.cx / w - 1;
  P(1, 1) = 2 * K.fy / h;
  P(1, 2) = 2 * K.cy / h - 1;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2 * f * n / (f - n);
  P(3, 2) = 1;
  return (P * X_WC.inverse().matrix()).cast<float>();
}

void Renderer::Impl::create_program() {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    TUDP_DEMAND(false, std::string("renderer shaders do not link: ") + log);
  }
  u_view_proj = glGetUniformLocation(program, "u_view_proj");
  u_eye = glGetUniformLocation(program, "u_eye");
  u_light = glGetUniformLocation(program, "u_light");
  u_ambient = glGetUniformLocation(program, "u_ambient");
  u_poses = glGetUniformLocation(program, "u_poses");
  u_colors = glGetUniformLocation(program, "u_colors");
  glUseProgram(program);
  glUniform1i(u_poses, 0);
  glUniform1i(u_colors, 1);
  const Eigen::Vector3f light = options.light_toward_W.normalized().cast<float>();
  glUniform3f(u_light, light.x(), light.y(), light.z());
  glUniform1f(u_ambient, options.ambient);
}

void Renderer::Impl::upload_geometry(const World& w) {
  destroy_geometry();
  // every shape of every part, placed in its part frame by X_PS
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  DrawMesh mesh;
  std::int32_t shape_index = 0;
  for (int p = 0; p < w.num_parts(); ++p) {
    const PartInfo& info = w.part(PartId{p});
    for (const ShapeInstance& s : info.shapes) {
      mesh.positions.clear();
      mesh.normals.clear();
      mesh.indices.clear();
      tessellate(s.shape, options.tessellation, mesh);
      const Eigen::Matrix3f R = s.X_PS.linear().cast<float>();
      const Eigen::Vector3f t = s.X_PS.translation().cast<float>();
      const auto first = static_cast<std::uint32_t>(vertices.size());
      for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const Eigen::Vector3f pos = R * mesh.positions[i] + t;
        const Eigen::Vector3f nor = R * mesh.normals[i];
        vertices.push_back(
            Vertex{{pos.x(), pos.y(), pos.z()}, {nor.x(), nor.y(), nor.z()}, shape_index, p, info.id.value});
      }
      for (std::uint32_t i : mesh.indices) indices.push_back(first + i);
      ++shape_index;
    }
  }
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
               indices.data(), GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(sizeof(Vertex));
  auto offset = [](size_t bytes) { return reinterpret_cast<const void*>(bytes); };
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, offset(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, offset(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 1, GL_INT, stride, offset(offsetof(Vertex, shape)));
  glEnableVertexAttribArray(3);
  glVertexAttribIPointer(3, 1, GL_INT, stride, offset(offsetof(Vertex, part)));
  glEnableVertexAttribArray(4);
  glVertexAttribIPointer(4, 1, GL_INT, stride, offset(offsetof(Vertex, id)));
  index_count = static_cast<GLsizei>(indices.size());
  // the texture buffers: 3 pose texels per part, 1 colour texel per shape
  parts = w.num_parts();
  pose_rows.assign(static_cast<size_t>(parts) * 12, 0.0F);
  shape_colors.assign(static_cast<size_t>(shape_index) * 4, 0.0F);
  make_texture_buffer(pose_buffer, pose_texture, pose_rows.size(), GL_TEXTURE0);
  make_texture_buffer(color_buffer, color_texture, shape_colors.size(), GL_TEXTURE1);
  world = &w;
  upload_colors(w);
  TUDP_DEMAND(glGetError() == GL_NO_ERROR, "uploading the world's geometry raised a GL error");
}

void Renderer::Impl::upload_colors(const World& w) {
  size_t k = 0;
  for (int p = 0; p < parts; ++p) {
    for (const ShapeInstance& s : w.part(PartId{p}).shapes) {
      const float c[4] = {s.color.r, s.color.g, s.color.b, s.color.a};
      for (float v : c) shape_colors[k++] = std::clamp(v, 0.0F, 1.0F);
    }
  }
  TUDP_DEMAND(k == shape_colors.size(), "a part's shape count changed after Renderer::load");
  glBindBuffer(GL_TEXTURE_BUFFER, color_buffer);
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(shape_colors.size() * sizeof(float)),
                  shape_colors.data());
  appearance_version = w.appearance_version();
}

void Renderer::Impl::upload_poses(const World& w) {
  for (int p = 0; p < parts; ++p) {
    const Eigen::Matrix<float, 3, 4> X = w.part_pose(PartId{p}).matrix().topRows<3>().cast<float>();
    float* row = pose_rows.data() + 12 * p;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) row[4 * r + c] = X(r, c);
    }
  }
  glBindBuffer(GL_TEXTURE_BUFFER, pose_buffer);
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(pose_rows.size() * sizeof(float)),
                  pose_rows.data());
}

void Renderer::Impl::ensure_framebuffer(int width, int height) {
  if (fb.fbo != 0 && fb.width == width && fb.height == height) return;
  if (fb.fbo != 0) {
    glDeleteFramebuffers(1, &fb.fbo);
    const GLuint rbs[] = {fb.color, fb.mask, fb.depth};
    glDeleteRenderbuffers(3, rbs);
  }
  fb.width = width;
  fb.height = height;
  glGenFramebuffers(1, &fb.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
  auto attach = [&](GLuint& rb, GLenum format, GLenum attachment) {
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
  };
  attach(fb.color, GL_RGBA8, GL_COLOR_ATTACHMENT0);
  attach(fb.mask, GL_R32I, GL_COLOR_ATTACHMENT1);
  attach(fb.depth, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  TUDP_DEMAND(glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE,
              "the renderer's framebuffer (RGBA8, R32I, DEPTH_COMPONENT32F) is incomplete");
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  rgba.resize(4 * n);
  depth_raw.resize(n);
  mask_raw.resize(n);
}

void Renderer::Impl::clear() {
  glBindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
  glDisable(GL_SCISSOR_TEST);
  const GLfloat color[] = {options.background.r, options.background.g, options.background.b,
                           options.background.a};
  const GLint zero[] = {0, 0, 0, 0};
  const GLfloat one = 1.0F;
  glClearBufferfv(GL_COLOR, 0, color);
  glClearBufferiv(GL_COLOR, 1, zero);
  glClearBufferfv(GL_DEPTH, 0, &one);
}

void Renderer::Impl::draw(const Eigen::Matrix4f& view_proj, const Vec3& eye_W, int x, int size) {
  glUseProgram(program);
  glBindVertexArray(vao);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, pose_texture);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_BUFFER, color_texture);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  // image rows run down the window's y, which mirrors the winding: front faces are clockwise
  glFrontFace(GL_CW);
  if (options.cull_back_faces) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  } else {
    glDisable(GL_CULL_FACE);
  }
  glViewport(x, 0, size, size);
  glScissor(x, 0, size, size);
  glEnable(GL_SCISSOR_TEST);
  glUniformMatrix4fv(u_view_proj, 1, GL_FALSE, view_proj.data());
  glUniform3f(u_eye, static_cast<float>(eye_W.x()), static_cast<float>(eye_W.y()),
              static_cast<float>(eye_W.z()));
  glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
}

void Renderer::Impl::destroy_geometry() {
  if (vao != 0) glDeleteVertexArrays(1, &vao);
  const GLuint buffers[] = {vbo, ibo, pose_buffer, color_buffer};
  glDeleteBuffers(4, buffers);
  const GLuint textures[] = {pose_texture, color_texture};
  glDeleteTextures(2, textures);
  vao = vbo = ibo = pose_buffer = pose_texture = color_buffer = color_texture = 0;
  index_count = 0;
  parts = 0;
  world = nullptr;
}

void Renderer::Impl::destroy() {
  destroy_geometry();
  if (fb.fbo != 0) {
    glDeleteFramebuffers(1, &fb.fbo);
    const GLuint rbs[] = {fb.color, fb.mask, fb.depth};
    glDeleteRenderbuffers(3, rbs);
    fb = GlFramebuffer{};
  }
  if (program != 0) glDeleteProgram(program);
  program = 0;
}

}  // namespace tudp::sim
