#include "policy/data.h"

#include <algorithm>
#include <sstream>

#include "sim/error.h"

namespace tudp::policy {

std::array<float, 3> normalize_position(const sim::Vec3& p, const ModelConfig& c) {
  std::array<float, 3> y{};
  for (int i = 0; i < 3; ++i) {
    y[static_cast<size_t>(i)] =
        static_cast<float>(2.0 * (p[i] - c.workspace_lo[i]) / (c.workspace_hi[i] - c.workspace_lo[i]) - 1.0);
  }
  return y;
}

std::array<float, 9> normalize_pose(const sim::Pose& X, const ModelConfig& c) {
  std::array<float, 9> y{};
  const auto p = normalize_position(X.translation(), c);
  std::copy(p.begin(), p.end(), y.begin());
  const sim::Mat3 R = X.linear();
  for (int i = 0; i < 3; ++i) {
    y[static_cast<size_t>(3 + i)] = static_cast<float>(R(i, 0));
    y[static_cast<size_t>(6 + i)] = static_cast<float>(R(i, 1));
  }
  return y;
}

sim::Pose denormalize_pose(const float* y, const ModelConfig& c) {
  sim::Vec3 p;
  for (int i = 0; i < 3; ++i) {
    p[i] =
        c.workspace_lo[i] + (static_cast<double>(y[i]) + 1.0) / 2.0 * (c.workspace_hi[i] - c.workspace_lo[i]);
  }
  // Gram-Schmidt on the two predicted columns
  sim::Vec3 a(y[3], y[4], y[5]), b(y[6], y[7], y[8]);
  if (a.norm() < 1e-9) a = sim::Vec3::UnitX();
  a.normalize();
  b -= a * a.dot(b);
  if (b.norm() < 1e-9) b = a.unitOrthogonal();
  b.normalize();
  sim::Mat3 R;
  R.col(0) = a;
  R.col(1) = b;
  R.col(2) = a.cross(b);
  sim::Pose X = sim::Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

sim::Action to_action(const float* y, float open_logit, float collide_logit, const ModelConfig& c) {
  sim::Pose X = denormalize_pose(y, c);
  if (c.clamp_position && c.position_lo.size() == 3 && c.position_hi.size() == 3) {
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<size_t>(i);
      X.translation()[i] = std::clamp(X.translation()[i], c.position_lo[k] - c.clamp_margin_m,
                                      c.position_hi[k] + c.clamp_margin_m);
    }
  }
  return sim::Action::from_pose(X, open_logit > 0.0F, collide_logit > 0.0F);
}

ModelConfig with_position_bounds(const ModelConfig& c, const std::vector<Sample>& samples) {
  ModelConfig out = c;
  if (!out.position_lo.empty() || samples.empty()) return out;
  sim::Vec3 lo = samples.front().target.position, hi = lo;
  for (const Sample& s : samples) {
    lo = lo.cwiseMin(s.target.position);
    hi = hi.cwiseMax(s.target.position);
  }
  out.position_lo = {lo.x(), lo.y(), lo.z()};
  out.position_hi = {hi.x(), hi.y(), hi.z()};
  return out;
}

namespace {
std::string vec3_text(const sim::Vec3& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

// throws unless `e` holds what a model of `c` would compute from the images it replaced
void check_encoding(const EncodedCameras& e, const ModelConfig& c) {
  const size_t C = c.cameras.size(), S = static_cast<size_t>(c.encoder_size);
  if (e.encoder_size != c.encoder_size || e.image_size != c.image_size || e.workspace_lo != c.workspace_lo ||
      e.workspace_hi != c.workspace_hi) {
    throw InputError("observation encoded for encoder_size " + std::to_string(e.encoder_size) +
                     ", image_size " + std::to_string(e.image_size) + " and the workspace " +
                     vec3_text(e.workspace_lo) + " to " + vec3_text(e.workspace_hi) +
                     " is read by a model of encoder_size " + std::to_string(c.encoder_size) +
                     ", image_size " + std::to_string(c.image_size) + " and the workspace " +
                     vec3_text(c.workspace_lo) + " to " + vec3_text(c.workspace_hi));
  }
  if (e.image.size() != C * 6 * S * S || (!e.object.empty() && e.object.size() != C * S * S)) {
    throw InputError("encoded observation holds " + std::to_string(e.image.size()) + " image and " +
                     std::to_string(e.object.size()) + " mask values, expected " +
                     std::to_string(C * 6 * S * S) + " and " + std::to_string(C * S * S) +
                     " or none (were its images released?)");
  }
}

// whether every camera of `o` has its object mask
bool has_object_masks(const Observation& o, const ModelConfig& c) {
  if (o.encoded.encoder_size > 0) return !o.encoded.object.empty();
  const size_t px = static_cast<size_t>(c.image_size) * static_cast<size_t>(c.image_size);
  for (const CameraObservation& cam : o.cameras)
    if (cam.object.size() != px) return false;
  return !o.cameras.empty();
}

// [C, S, S] of `o`'s object masks at the encoder's size: an encoder pixel is an object's when most
// of the image pixels it averages are. An encoded observation's are copied as they are: the caller
// has read its image with observation_image, which checks the encoding, and has_object_masks
void object_mask(const Observation& o, const ModelConfig& c, std::uint8_t* out) {
  if (o.encoded.encoder_size > 0) {
    std::copy(o.encoded.object.begin(), o.encoded.object.end(), out);
    return;
  }
  const int S = c.encoder_size, F = c.image_size / c.encoder_size;
  for (size_t ci = 0; ci < c.cameras.size(); ++ci) {
    const std::vector<std::uint8_t>& object = o.cameras[ci].object;
    for (int v = 0; v < S; ++v) {
      for (int u = 0; u < S; ++u) {
        int n = 0;
        for (int dv = 0; dv < F; ++dv)
          for (int du = 0; du < F; ++du)
            n += object[static_cast<size_t>((v * F + dv) * c.image_size + (u * F + du))];
        out[(ci * static_cast<size_t>(S) + static_cast<size_t>(v)) * static_cast<size_t>(S) +
            static_cast<size_t>(u)] = 2 * n > F * F ? 1 : 0;
      }
    }
  }
}
}  // namespace

void observation_image(const Observation& o, const ModelConfig& c, float* out) {
  if (o.encoded.encoder_size > 0) {
    check_encoding(o.encoded, c);
    std::copy(o.encoded.image.begin(), o.encoded.image.end(), out);
    return;
  }
  const int S = c.encoder_size, F = c.image_size / c.encoder_size;
  const sim::Vec3 centre = (c.workspace_lo + c.workspace_hi) / 2,
                  half = (c.workspace_hi - c.workspace_lo) / 2;
  for (size_t ci = 0; ci < c.cameras.size(); ++ci) {
    const CameraObservation& cam = o.cameras[ci];
    float* base = out + ci * 6 * S * S;
    for (int v = 0; v < S; ++v) {
      for (int u = 0; u < S; ++u) {
        double acc[6] = {0, 0, 0, 0, 0, 0};
        for (int dv = 0; dv < F; ++dv) {
          for (int du = 0; du < F; ++du) {
            const size_t i = static_cast<size_t>((v * F + dv) * c.image_size + (u * F + du));
            for (int k = 0; k < 3; ++k) {
              acc[k] += cam.rgb[3 * i + static_cast<size_t>(k)] / 255.0;
              acc[3 + k] +=
                  std::clamp((cam.points_W[3 * i + static_cast<size_t>(k)] - centre[k]) / half[k], -3.0, 3.0);
            }
          }
        }
        for (int k = 0; k < 6; ++k) base[(k * S + v) * S + u] = static_cast<float>(acc[k] / (F * F));
      }
    }
  }
}

void encode_cameras(Observation& o, const ModelConfig& c) {
  if (o.encoded.encoder_size > 0) {
    check_encoding(o.encoded, c);
    return;
  }
  check_observation(o, c.cameras, c.image_size);
  const size_t C = c.cameras.size(), S = static_cast<size_t>(c.encoder_size);
  EncodedCameras e;
  e.encoder_size = c.encoder_size;
  e.image_size = c.image_size;
  e.workspace_lo = c.workspace_lo;
  e.workspace_hi = c.workspace_hi;
  e.image.resize(C * 6 * S * S);
  observation_image(o, c, e.image.data());
  if (has_object_masks(o, c)) {
    e.object.resize(C * S * S);
    object_mask(o, c, e.object.data());
  }
  release_images(o);
  o.encoded = std::move(e);
}

void release_images(Observation& o) {
  for (CameraObservation& cam : o.cameras) {
    std::vector<std::uint8_t>().swap(cam.rgb);
    std::vector<float>().swap(cam.depth);
    std::vector<float>().swap(cam.points_W);
    std::vector<std::uint8_t>().swap(cam.object);
  }
  std::vector<float>().swap(o.encoded.image);
  std::vector<std::uint8_t>().swap(o.encoded.object);
}

nn::Batch make_batch(const std::vector<const Observation*>& obs,
                     const std::vector<const sim::Action*>& targets, const Vocabulary& vocabulary,
                     const ModelConfig& c, const std::function<void(size_t)>& row_written) {
  const int64_t B = static_cast<int64_t>(obs.size()), C = static_cast<int64_t>(c.cameras.size()),
                S = c.encoder_size;
  nn::Batch b;
  b.image = torch::empty({B, C, 6, S, S});
  b.history = torch::zeros({B, c.history, 10});
  b.words = torch::zeros({B, c.max_words}, torch::kLong);
  // Batch::object, when every camera of every observation has its mask (training samples)
  const bool masks =
      !targets.empty() && !obs.empty() &&
      std::all_of(obs.begin(), obs.end(), [&](const Observation* o) { return has_object_masks(*o, c); });
  if (masks) b.object = torch::zeros({B, C, S, S}, torch::kBool);
  std::vector<std::uint8_t> mask(static_cast<size_t>(C * S * S));
  auto h = b.history.accessor<float, 3>();
  for (int64_t i = 0; i < B; ++i) {
    const Observation& o = *obs[static_cast<size_t>(i)];
    observation_image(o, c, b.image[i].data_ptr<float>());
    if (masks) {
      object_mask(o, c, mask.data());
      bool* row = b.object[i].data_ptr<bool>();
      for (size_t k = 0; k < mask.size(); ++k) row[k] = mask[k] != 0;
    }
    // the last `history` keyframe poses, oldest first, the oldest repeated when there are fewer
    const int n = static_cast<int>(o.gripper_history.size());
    for (int k = 0; k < c.history; ++k) {
      if (n == 0) break;
      const int src = std::clamp(n - c.history + k, 0, n - 1);
      const auto y = normalize_pose(o.gripper_history[static_cast<size_t>(src)], c);
      for (int d = 0; d < 9; ++d) h[i][k][d] = y[static_cast<size_t>(d)];
      h[i][k][9] = (k == c.history - 1 && o.gripper_open) ? 1.0F : 0.0F;
    }
    const auto ids = vocabulary.encode(o.instruction, c.max_words);
    for (int k = 0; k < c.max_words; ++k) b.words[i][k] = ids[static_cast<size_t>(k)];
    if (row_written) row_written(static_cast<size_t>(i));
  }
  if (!targets.empty()) {
    b.target = torch::empty({B, 9});
    b.open = torch::empty({B});
    b.collide = torch::empty({B});
    b.focus = torch::empty({B, 3});
    b.has_focus = torch::zeros({B});
    b.at_start = torch::zeros({B}, torch::kBool);
    for (int64_t i = 0; i < B; ++i) b.at_start[i] = at_episode_start(*obs[static_cast<size_t>(i)]);
    for (int64_t i = 0; i < B; ++i) {
      const sim::Action& a = *targets[static_cast<size_t>(i)];
      const auto y = normalize_pose(a.pose(), c);
      for (int d = 0; d < 9; ++d) b.target[i][d] = y[static_cast<size_t>(d)];
      b.open[i] = a.open() ? 1.0F : 0.0F;
      b.collide[i] = a.ignores_collisions() ? 1.0F : 0.0F;
      for (int d = 0; d < 3; ++d) b.focus[i][d] = y[static_cast<size_t>(d)];
    }
  }
  return b;
}

std::vector<double> Policy::rate(const Observation&, const std::vector<sim::Action>&) {
  throw std::logic_error(name() +
                         " policy asked to rate actions, which it cannot (rates_actions() is false)");
}

void check_observation(const Observation& o, const std::vector<std::string>& cameras, int image_size) {
  if (o.cameras.size() != cameras.size()) {
    throw InputError("observation has " + std::to_string(o.cameras.size()) + " cameras, expected " +
                     std::to_string(cameras.size()));
  }
  const size_t px = static_cast<size_t>(image_size) * static_cast<size_t>(image_size);
  for (size_t i = 0; i < cameras.size(); ++i) {
    const CameraObservation& c = o.cameras[i];
    if (c.name != cameras[i])
      throw InputError("observation camera " + std::to_string(i) + " is '" + c.name + "', expected '" +
                       cameras[i] + "'");
    if (o.encoded.encoder_size > 0) {  // its pixels are the encoding's, which the model checks
      if (c.size != image_size || o.encoded.image_size != image_size)
        throw InputError("observation camera '" + c.name + "' is " + std::to_string(c.size) +
                         " px (encoded from " + std::to_string(o.encoded.image_size) + " px), expected " +
                         std::to_string(image_size));
      continue;
    }
    if (c.size != image_size || c.rgb.size() != 3 * px || c.points_W.size() != 3 * px) {
      throw InputError("observation camera '" + c.name + "' is " + std::to_string(c.size) + "x" +
                       std::to_string(c.size) + " (rgb " + std::to_string(c.rgb.size()) + " values, points " +
                       std::to_string(c.points_W.size()) + "), expected " + std::to_string(image_size) + "x" +
                       std::to_string(image_size) + " (" + std::to_string(3 * px) + " values each)");
    }
  }
}

}  // namespace tudp::policy
