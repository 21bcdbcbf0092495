// A dataset exported in robomimic's HDF5 layout, so the demos load in robomimic, LeRobot's converters
// and any h5py script. One file holds the episodes of one or more dataset folders:
//
//   data                          attrs total (samples), env_args (JSON: env_name, tasks, cameras, ...)
//   data/demo_<i>                 attrs num_samples, task, variation, instruction, instructions (JSON),
//                                 split, episode, seed, source (<task>/episode<k>)
//     actions        (N, 9) f64   the next keyframe's action [x y z qx qy qz qw gripper_open
//                                 ignore_collisions], world frame, as low_dim.json
//     rewards        (N,)  f64    1 on the last sample (the demo succeeded), else 0
//     dones          (N,)  i64    1 on the last sample, else 0
//     obs/<camera>_rgb        (N, H, W, 3) u8
//     obs/<camera>_depth      (N, H, W, 1) f32 metres along the optical axis, 0 where nothing was hit
//     obs/<camera>_mask       (N, H, W, 1) u16 object ids
//     obs/<camera>_intrinsics (N, 3, 3) f64, obs/<camera>_extrinsics (N, 4, 4) f64 (X_WC)
//     obs/eef_pos (N, 3), obs/eef_quat (N, 4) xyzw, obs/gripper_open (N, 1), obs/gripper_qpos (N, 2),
//     obs/joint_pos (N, 7), obs/joint_vel (N, 7)  f64, the robot at the observed frame
//     obs/frame      (N,)  i64    the observation's frame in the episode (20 Hz)
//   mask/train, mask/valid, mask/test   the demos of each split (fixed-length strings "demo_<i>"),
//   mask/<task>                          and of each task, robomimic's filter keys
//
// One sample per stored observation that has a keyframe after it (what training reads): frame 0, each
// keyframe but the last, and the frames `demos --every-nth` stored between them. Images are chunked one
// sample per chunk and deflated (or stored contiguously with compression 0); the file carries no
// timestamps, so the same datasets give the same bytes. tools/robomimic_reader.py reads it without h5py.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tudp::tasks {

struct RobomimicOptions {
  std::vector<std::string> tasks;  // the tasks to export (empty: every task the datasets hold)
  int compression = 4;             // gzip level of the image arrays, 0-9 (0: uncompressed, contiguous)
  bool progress = true;            // a progress bar on stderr
};

struct RobomimicSummary {
  int demos = 0;
  int samples = 0;
  std::map<std::string, int> demos_per_mask;  // "train", "valid", "test" and each task
  std::uintmax_t bytes = 0;                   // the file's size
};

// Exports every complete episode of `datasets` (DIR/<task>/episode<k> folders, each read and validated
// as training reads it), in the order of the datasets, then the registry's tasks, then the episodes,
// into `out` (written to a temporary name beside it and renamed, so a failure leaves an existing file
// as it was). InputError naming the input for a missing dataset, an unknown task, a dataset without
// episodes, a bad compression level or an unwritable `out`.
RobomimicSummary export_robomimic(const std::vector<std::filesystem::path>& datasets,
                                  const std::filesystem::path& out, const RobomimicOptions& options);

}  // namespace tudp::tasks
