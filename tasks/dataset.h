// The demonstration dataset on disk, laid out like RLBench's so people in the field recognise it:
//
//   DIR/<task>/episode<k>/
//     meta.json            task, split, index, variation, seeds, tries, instructions, cameras, image
//                          size, generator version, the resolved generation config
//     low_dim.json         every recorded frame (time, joint positions and velocities, finger
//                          positions, TCP pose xyzw, gripper open), the keyframes, one action per
//                          keyframe ([x, y, z, qx, qy, qz, qw, gripper_open, ignore_collisions]),
//                          and the stored observations (frame, per camera intrinsics and X_WC)
//     <camera>_rgb/<frame>.png     8-bit RGB
//     <camera>_depth/<frame>.png   16-bit depth in millimetres
//     <camera>_mask/<frame>.png    16-bit object ids
//   DIR/<task>/episode<k>.failed.json   when every try of the scripted demo failed (and why)
//
// Observations are stored at frame 0, at every keyframe and, as a setting, at every n-th frame in
// between (PerAct's demo augmentation). An episode is written into a hidden temporary folder and
// renamed into place, so a killed generator never leaves a half episode that the reader accepts.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "tasks/demo.h"

namespace tudp::sim {
class Renderer;
}

namespace tudp::tasks {

inline constexpr const char* kGeneratorVersion = "tudp-bench demos 1";

enum class Split { kTrain, kVal, kTest };
Split parse_split(const std::string& name);  // InputError for anything but train, val, test
const char* to_string(Split split);

// The seed of episode k of a task's split: one hash of (base, task, split, k), so splits never share
// an episode; the variation is drawn uniformly from it.
Seed episode_seed(Seed base, const std::string& task, Split split, int k);
int episode_variation(Seed episode_seed, int variations);

struct CameraRecord {
  std::string name;
  sim::CameraIntrinsics K;
  sim::Pose X_WC = sim::Pose::Identity();
  double near_m = 0, far_m = 0;
};

struct ObservationRecord {
  int frame = 0;
  std::vector<CameraRecord> cameras;
};

struct EpisodeMeta {
  std::string task;
  Split split = Split::kTrain;
  int index = 0;
  int variation = 0;
  Seed seed;       // the episode's
  Seed demo_seed;  // the try that succeeded
  int tries = 1;
  std::vector<std::string> instructions;
  int image_size = 128;
  std::vector<std::string> cameras;
  std::string generator = kGeneratorVersion;
  nlohmann::json config;  // the resolved generation config
};

struct Episode {
  std::filesystem::path dir;
  EpisodeMeta meta;
  std::vector<sim::RobotFrame> frames;
  std::vector<int> keyframes;
  std::vector<sim::Action> actions;  // one per keyframe
  std::vector<ObservationRecord> observations;
};

struct WriteOptions {
  int image_size = 128;
  std::vector<std::string> cameras = sim::default_camera_names();
  int every_nth = 0;  // also store every n-th frame between keyframes (0 = keyframes only)
};

std::filesystem::path episode_dir(const std::filesystem::path& root, const std::string& task, int k);
std::filesystem::path failure_path(const std::filesystem::path& root, const std::string& task, int k);
// the episode is complete (its folder was renamed into place) or recorded as failed
bool episode_done(const std::filesystem::path& root, const std::string& task, int k);

// Renders the demo's stored observations (restoring the world to each frame's state) and writes the
// episode atomically. `world` is the demo's world; `renderer` has it loaded.
void write_episode(const std::filesystem::path& root, const EpisodeMeta& meta, const Demo& demo,
                   sim::World& world, sim::Renderer& renderer, const WriteOptions& options);
void write_failure(const std::filesystem::path& root, const std::string& task, int k,
                   const nlohmann::json& why);

// Reads and validates an episode: meta.json and low_dim.json against the schema, and every stored
// image present, decodable and of the stated size. Throws InputError naming the episode and the file.
Episode read_episode(const std::filesystem::path& dir);
// the complete episodes of a task, by index
std::vector<std::filesystem::path> list_episodes(const std::filesystem::path& root, const std::string& task);

// One stored observation's images, decoded.
struct ObservationImages {
  struct Camera {
    std::vector<std::uint8_t> rgb;
    std::vector<float> depth;
    std::vector<std::int32_t> mask;
  };
  std::vector<Camera> cameras;  // in the episode's camera order
};
ObservationImages load_observation(const Episode& episode, size_t observation);

}  // namespace tudp::tasks
