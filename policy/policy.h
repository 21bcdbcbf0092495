// The torch-free interface to a policy: eval/ and tools/ include only this (and config.h); torch
// stays inside policy/'s own translation units. A policy maps one observation to one keyframe action
// and says how many denoising iterations it used and how long it took.
//
// Observations are plain arrays: per camera the RGB image, the metric depth, the world-frame point
// cloud (each square, top row first) and the camera's intrinsics and extrinsics; the last three
// keyframe gripper poses (xyzw, oldest first) and the gripper state; the instruction text. The task
// name and variation are for logging only and are never a policy input.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "policy/methods.h"
#include "sim/action.h"
#include "sim/camera.h"
#include "sim/rng.h"

namespace tudp::policy {

struct CameraObservation {
  std::string name;
  int size = 0;
  std::vector<std::uint8_t> rgb;  // (size x size x 3)
  std::vector<float> depth;       // (size x size) m along the optical axis
  std::vector<float> points_W;    // (size x size x 3) m, world frame
  // (size x size) 1 where the pixel shows one of the task's objects (not the robot, the table or the
  // floor); training samples only, for train.object_yaw_deg and object_shift_m. Empty: not known
  std::vector<std::uint8_t> object;
};

// An observation's cameras as one model reads them (policy::encode_cameras): each camera's rgb and
// normalised points area-averaged to the encoder's size, and its object mask at that size. A training
// set keeps this in place of the full-size images (about 0.4 MB a sample with four cameras at 128 px
// and an encoder of 64, against 1.3 MB); a model of other sizes or another workspace refuses it.
struct EncodedCameras {
  int encoder_size = 0;  // 0: not encoded, the cameras' images are what a model reads
  int image_size = 0;    // the cameras' size before
  sim::Vec3 workspace_lo = sim::Vec3::Zero(), workspace_hi = sim::Vec3::Zero();  // the points' normalisation
  std::vector<float> image;          // [cameras, 6, S, S]: rgb in [0, 1], then xyz in workspace units
  std::vector<std::uint8_t> object;  // [cameras, S, S]; empty: the cameras had no object masks
};

struct Observation {
  // once encoded (`encoded.encoder_size` > 0), each camera keeps its name and size and no pixels
  std::vector<CameraObservation> cameras;
  EncodedCameras encoded;
  // the TCP at the episode start and after each keyframe action so far, oldest first (the model uses
  // the last ModelConfig::history of them)
  std::vector<sim::Pose> gripper_history;
  bool gripper_open = true;
  std::string instruction;
  std::string task;   // logging only
  int variation = 0;  // logging only
};

// Whether `o` is an episode's start: the arm at its start pose, the start pose alone in its history
// (a training sample's target is then the episode's first keyframe)
inline bool at_episode_start(const Observation& o) {
  return o.gripper_history.size() <= 1;
}

struct PolicyOutput {
  sim::Action action;
  int iterations = 0;         // denoising iterations actually run
  double inference_ms = 0;    // encoder included
  std::vector<double> steps;  // TUDP: the length of each denoising step (what early termination tests)
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  // the cameras and image size the policy expects; act() refuses anything else
  virtual std::vector<std::string> cameras() const = 0;
  virtual int image_size() const = 0;
  // one action; `seed` draws the denoising noise (the same seed gives the same action)
  virtual PolicyOutput act(const Observation& observation, Seed seed) = 0;
  // Whether the policy can rate actions it did not choose itself: TUDP's action discrimination (the
  // score branch of a checkpoint trained with tudp.action_wise); the baseline and scripted policies
  // cannot
  virtual bool rates_actions() const { return false; }
  // How good each of `actions` is at this observation in the policy's own judgement, in [0, 1]
  // (TUDP: the score branch's sigmoid, its estimate that the action lies near a demonstrated one);
  // only called when rates_actions()
  virtual std::vector<double> rate(const Observation& observation, const std::vector<sim::Action>& actions);
};

// Loads a checkpoint written by `tudp-bench train`. `iterations` overrides the checkpoint's number
// of denoising iterations (N for TUDP, K DDIM steps for the baseline) when > 0; `method` refuses a
// checkpoint of another method when set. Throws InputError naming the file for a missing,
// truncated or foreign file, or one of the wrong method.
struct LoadOptions {
  int iterations = 0;
  std::optional<Method> method;
  bool early_termination = true;  // TUDP only: stop when a step is below delta
  double delta = -1;              // TUDP only: overrides the checkpoint's delta when >= 0
  // TUDP only, overrides the checkpoint's tudp.step when set: kField (the paper's y <- y - eps(y),
  // each step at most the velocity limit v) or kTarget (y <- D(y), the point the field leads to, at
  // once; needs a checkpoint with tudp.field_output target)
  std::optional<TudpStep> tudp_step;
  // overrides the checkpoint's model.anchor_window (normalised units) when set: the anchored readout
  // then averages only the anchors within it of the most attended one, where it was trained with
  // whatever the checkpoint says (0 = over every anchor)
  std::optional<double> anchor_window;
  // overrides the checkpoint's model.clamp_position when set (a checkpoint without the training
  // keyframes' box, from before the setting, refuses true)
  std::optional<bool> clamp_position;
  // TUDP only: each action starts from this many draws and keeps the end point its score branch
  // (the action discrimination) rates highest; 1 = one draw, as trained and as the paper. A
  // checkpoint without a trained score branch (the baseline, tudp.action_wise off) refuses more
  int candidates = 1;
};
inline constexpr int kMaxCandidates = 64;
std::unique_ptr<Policy> load_policy(const std::filesystem::path& checkpoint, const LoadOptions& options = {});

// Checks an observation against what a policy expects; throws InputError with the expected and the
// actual shapes.
void check_observation(const Observation& o, const std::vector<std::string>& cameras, int image_size);

}  // namespace tudp::policy
