#include "eval/observations.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "sim/camera.h"
#include "sim/error.h"
#include "tasks/dataset.h"
#include "tasks/env.h"
#include "tasks/image_io.h"
#include "tasks/registry.h"

namespace tudp::eval {

SampleOptions sample_options(const policy::ModelConfig& model, std::vector<std::string> tasks) {
  SampleOptions so;
  so.tasks = std::move(tasks);
  so.cameras = model.cameras;
  so.image_size = model.image_size;
  so.history = model.history;
  return so;
}

namespace fs = std::filesystem;

SampleOptions training_sample_options(const policy::PolicyConfig& config, std::vector<std::string> tasks,
                                      const fs::path& urdf) {
  SampleOptions so = sample_options(config.model, std::move(tasks));
  so.encode_for = config.model;
  if (config.train.turns_objects()) {
    so.object_ids_from = tasks::first_object_id(
        std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(urdf)));
  }
  return so;
}

namespace {

policy::CameraObservation camera_from_disk(const tasks::CameraRecord& rec,
                                           tasks::ObservationImages::Camera& img, int size,
                                           std::int32_t object_ids_from) {
  policy::CameraObservation c;
  c.name = rec.name;
  c.size = size;
  if (object_ids_from > 0) {
    c.object.resize(img.mask.size());
    for (size_t i = 0; i < img.mask.size(); ++i) c.object[i] = img.mask[i] >= object_ids_from ? 1 : 0;
  }
  c.rgb = std::move(img.rgb);
  c.depth = std::move(img.depth);
  for (float& d : c.depth) d = tasks::observed_depth(d, rec.far_m);
  sim::depth_to_points(rec.K, rec.X_WC, c.depth, c.points_W);
  return c;
}

// Proprioception: the TCP at the episode's start and at the keyframes up to `frame`, the last
// `history` of them, oldest first: what a rollout feeds the policy (the start pose, then the pose
// after each action). Before, the start was left out past frame 0, so a rollout's second step saw
// [start, start, approach] where training had shown [approach x 3]
std::vector<sim::Pose> past_poses(const tasks::Episode& e, int frame, int history) {
  std::vector<sim::Pose> poses;
  std::vector<int> past = {0};
  for (int k : e.keyframes) {
    if (k > 0 && k < frame) past.push_back(k);
  }
  if (frame > 0) past.push_back(frame);
  const size_t first =
      past.size() > static_cast<size_t>(history) ? past.size() - static_cast<size_t>(history) : 0;
  for (size_t i = first; i < past.size(); ++i) {
    poses.push_back(e.frames[static_cast<size_t>(past[i])].X_WT);
  }
  return poses;
}

// The point a free-space target (action k0) prepares for: the first keyframe after it where the
// gripper closes or opens, if the target itself does neither
std::optional<sim::Vec3> focus_after(const tasks::Episode& e, size_t k0, bool gripper_open) {
  bool open = gripper_open;
  for (size_t k = k0; k < e.actions.size(); ++k) {
    if (e.actions[k].open() != open) {
      if (k > k0) return e.actions[k].pose().translation();
      break;
    }
    open = e.actions[k].open();
  }
  return std::nullopt;
}

// the training samples of one episode (one per observation before its last keyframe), appended
void append_episode_samples(const tasks::Episode& e, const fs::path& dir, const SampleOptions& o,
                            std::vector<policy::Sample>& out) {
  if (e.meta.image_size != o.image_size) {
    throw InputError("episode '" + dir.string() + "' has images of " + std::to_string(e.meta.image_size) +
                     " px, the policy expects " + std::to_string(o.image_size));
  }
  // the cameras the policy wants, in its order
  std::vector<size_t> order;
  for (const auto& cam : o.cameras) {
    const auto it = std::find(e.meta.cameras.begin(), e.meta.cameras.end(), cam);
    if (it == e.meta.cameras.end())
      throw InputError("episode '" + dir.string() + "' has no camera '" + cam + "'");
    order.push_back(static_cast<size_t>(it - e.meta.cameras.begin()));
  }
  for (size_t oi = 0; oi < e.observations.size(); ++oi) {
    const int frame = e.observations[oi].frame;
    // the next keyframe after this frame is the target
    const auto next = std::upper_bound(e.keyframes.begin(), e.keyframes.end(), frame);
    if (next == e.keyframes.end()) continue;
    tasks::ObservationImages images = tasks::load_observation(e, oi);
    policy::Sample s;
    s.episode = e.meta.index;
    s.target = e.actions[static_cast<size_t>(next - e.keyframes.begin())];
    for (size_t ci : order) {
      s.observation.cameras.push_back(camera_from_disk(e.observations[oi].cameras[ci], images.cameras[ci],
                                                       o.image_size, o.object_ids_from));
    }
    s.observation.gripper_history = past_poses(e, frame, o.history);
    s.observation.gripper_open = e.frames[static_cast<size_t>(frame)].gripper_open;
    s.focus = focus_after(e, static_cast<size_t>(next - e.keyframes.begin()), s.observation.gripper_open);
    Rng r(seed_hash(e.meta.seed, "instruction", {static_cast<std::uint64_t>(frame)}));
    s.observation.instruction = e.meta.instructions[static_cast<size_t>(r.below(e.meta.instructions.size()))];
    s.paraphrases = e.meta.instructions;
    s.observation.task = e.meta.task;
    s.observation.variation = e.meta.variation;
    out.push_back(std::move(s));
  }
}

}  // namespace

std::vector<policy::Sample> load_training_samples(const fs::path& data, const SampleOptions& o,
                                                  int* episodes_read) {
  if (!fs::is_directory(data)) throw InputError("dataset '" + data.string() + "' is not a directory");
  std::vector<std::string> task_names = o.tasks;
  if (task_names.empty()) {
    for (const auto& entry : fs::directory_iterator(data)) {
      if (entry.is_directory() && entry.path().filename().string()[0] != '.')
        task_names.push_back(entry.path().filename().string());
    }
    std::sort(task_names.begin(), task_names.end());
  }
  std::vector<policy::Sample> out;
  int read = 0;
  for (const auto& task : task_names) {
    const auto episodes = tasks::list_episodes(data, task);
    if (episodes.empty())
      throw InputError("dataset '" + data.string() + "' has no complete episodes of task '" + task + "'");
    int used = 0;
    for (const fs::path& dir : episodes) {
      if (o.max_episodes >= 0 && used >= o.max_episodes) break;
      ++used;
      ++read;
      const size_t first = out.size();
      append_episode_samples(tasks::read_episode(dir), dir, o, out);
      if (o.encode_for) {
        try {
          for (size_t i = first; i < out.size(); ++i)
            policy::encode_cameras(out[i].observation, *o.encode_for);
        } catch (const InputError& e) {
          throw InputError("episode '" + dir.string() + "': " + e.what());
        }
      }
    }
  }
  if (episodes_read) *episodes_read = read;
  return out;
}

policy::Observation observation_from_frames(const std::vector<sim::CameraFrame>& frames,
                                            const std::vector<sim::Pose>& gripper_history, bool gripper_open,
                                            const std::string& instruction) {
  policy::Observation o;
  for (const sim::CameraFrame& f : frames) {
    policy::CameraObservation c;
    c.name = f.camera;
    c.size = f.size;
    c.rgb = f.rgb;
    c.depth = f.depth;
    for (float& d : c.depth)
      d = tasks::observed_depth(tasks::stored_mm_to_depth(tasks::depth_to_stored_mm(d, f.far_m)), f.far_m);
    sim::depth_to_points(f.K, f.X_WC, c.depth, c.points_W);
    o.cameras.push_back(std::move(c));
  }
  o.gripper_history = gripper_history;
  o.gripper_open = gripper_open;
  o.instruction = instruction;
  return o;
}

policy::Vocabulary task_vocabulary() {
  std::vector<std::string> sentences;
  for (const tasks::Task* t : tasks::all_tasks()) {
    for (int v = 0; v < t->variations(); ++v) {
      for (auto& s : t->instructions(v)) sentences.push_back(s);
    }
  }
  return policy::Vocabulary(sentences);
}

}  // namespace tudp::eval
