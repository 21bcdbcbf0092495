// The field a checkpoint denoises along, sampled over a plane of the action space (the paper's
// velocity-field figure, specs/TUDP.md comparison 6): for one observation, the noisy action y is moved
// over a horizontal plane through the label action (world x and y vary; z, the rotation and the
// gripper are the label's) and the network's eps(x, y) is read at every grid point.
//
// TUDP's panels: the ideal conditional field eps(y | label) of its training target, the learned
// time-unified field eps(x, y) and the discrimination score s(x, y). The baseline's: its predicted
// noise eps(x, y_t, t) at the first (noisiest, t = T - 1) and the last (t = 0) timestep of its
// sampler, read as eps whatever ddpm.prediction is. Each point holds |eps| over the 9 normalised
// dimensions and the in-plane part of -eps (where an iterate at that point moves). Torch-free.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "policy/methods.h"
#include "policy/sample.h"

namespace tudp::policy {

struct FieldOptions {
  int resolution = 33;     // grid points per axis (>= 3)
  double half_width = 0;   // m either side of the label; 0: the whole workspace (the action space)
  std::uint64_t seed = 0;  // draws the noise of the one prediction marked on the figure
};

struct FieldPanel {
  std::string title;  // e.g. "TUDP: learned eps(x, y)"
  std::string value;  // what `magnitude` holds: "|eps|" or "score s"
  int timestep = -1;  // the baseline's t; -1 for TUDP
  // row-major, resolution x resolution, row 0 at the lowest y: |eps| (or s), and -eps in the plane
  // (normalised units; all 0 for the score)
  std::vector<double> magnitude, move_x, move_y;
};

struct VelocityField {
  Method method = Method::kTudp;
  std::string checkpoint, task, instruction;
  int sample = 0, episode = 0, variation = 0;
  int resolution = 0;
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;             // the plane's extent (m, world frame)
  double z = 0;                                              // the plane's height: the label's (m)
  double label_x = 0, label_y = 0;                           // the label action's position (m)
  double predicted_x = 0, predicted_y = 0, predicted_z = 0;  // the checkpoint's action for this sample
  int iterations = 0;                                        // the denoising iterations it used
  std::vector<FieldPanel> panels;
};

// Samples `sample`'s field from `checkpoint` (InputError naming the file for a missing or foreign
// checkpoint, or an observation of other cameras or size).
VelocityField velocity_field(const std::filesystem::path& checkpoint, const Sample& sample, int index,
                             const FieldOptions& options = {});

nlohmann::json to_json(const VelocityField& f);

}  // namespace tudp::policy
