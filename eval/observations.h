// Between the task layer's data and the policy's plain observations: training samples from a
// dataset on disk, observations from rendered camera frames at evaluation, and the instruction
// vocabulary of every registered task.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "policy/config.h"
#include "policy/sample.h"
#include "policy/vocabulary.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace tudp::eval {

struct SampleOptions {
  std::vector<std::string> tasks;    // empty: every task folder in the dataset
  std::vector<std::string> cameras;  // in this order; must be stored in the dataset
  int image_size = 128;
  int max_episodes = -1;  // per task; -1 = all
  int history = 3;        // keyframe gripper poses kept
  // > 0: each camera's CameraObservation::object from its mask, the pixels of ids from this one on
  // (tasks::first_object_id of the robot the dataset was made with); 0: none (what training needs
  // only for train.object_yaw_deg and object_shift_m)
  std::int32_t object_ids_from = 0;
  // set: each sample's cameras encoded for this model as its episode is read (policy::encode_cameras),
  // the full-size images dropped (a third of the memory; what the model computes is the same); unset:
  // the observations as stored
  std::optional<policy::ModelConfig> encode_for;
};

// the samples a model of `model` reads (its cameras, image size and history), of `tasks` (empty: all)
SampleOptions sample_options(const policy::ModelConfig& model, std::vector<std::string> tasks = {});

// What a training of `config` reads: sample_options of its model, the object masks (from the ids of
// tasks::first_object_id of the robot at `urdf`) when its augmentation needs them, and the cameras
// encoded for its model as they are read
SampleOptions training_sample_options(const policy::PolicyConfig& config, std::vector<std::string> tasks,
                                      const std::filesystem::path& urdf);

// Every stored observation that has a next keyframe, paired with that keyframe's action. The
// instruction of each sample is one of its episode's paraphrases, chosen by a hash of (episode seed,
// frame). Throws InputError naming the dataset, the episode and the file on any problem.
std::vector<policy::Sample> load_training_samples(const std::filesystem::path& data,
                                                  const SampleOptions& options, int* episodes_read = nullptr);

// A policy observation of the world now from rendered frames, with the depth as a dataset holds it:
// whole millimetres (tasks/image_io.h), nothing hit on the far plane, and the points lifted from that
// depth as load_training_samples lifts them. A policy trained on a dataset sees in rollouts exactly what
// training showed it; with the renderer's continuous depth instead, E38's checkpoint put the same
// state's grasp 2 cm off (results/learning, round 7).
policy::Observation observation_from_frames(const std::vector<sim::CameraFrame>& frames,
                                            const std::vector<sim::Pose>& gripper_history, bool gripper_open,
                                            const std::string& instruction);

// The vocabulary of every instruction of every variation of every registered task.
policy::Vocabulary task_vocabulary();

}  // namespace tudp::eval
