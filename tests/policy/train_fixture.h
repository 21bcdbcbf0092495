// What the TrainTest files share (train_test.cpp: learning; checkpoint_test.cpp: checkpoints, resume,
// bad input, the field figure): a small real dataset, made once per test process, and a small model.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "eval/observations.h"
#include "policy/config.h"
#include "policy/policy.h"
#include "policy/sample.h"

namespace tudp::policy::train_fixture {

// 10 scripted demos of open_drawer, front and wrist cameras at 64 px, made once for the test process
const std::filesystem::path& dataset();
// 5 scripted demos of open_drawer's val split (never trained on), same cameras and size
const std::filesystem::path& val_dataset();
// how dataset()'s samples are read: its front and wrist cameras at 64 px, and with `object_masks`
// each camera's mask of the task's objects (the first object id after the Panda's links), which
// train.object_yaw_deg and object_shift_m need
eval::SampleOptions sample_options(bool object_masks = false);
// the training samples of dataset(), read with sample_options()
std::vector<Sample> samples();
// a small model over those cameras (encoder 32, batch 16, lr 1e-3, one thread, cpu)
PolicyConfig small_config(const std::string& method, int steps);
// an empty scratch directory of this process
std::filesystem::path scratch(const std::string& name);
// the whole file's bytes (empty when it cannot be read)
std::string file_bytes(const std::filesystem::path& file);
// the median distance (m) between predicted and demonstrated keyframe positions on the samples
double median_error(Policy& p, const std::vector<Sample>& data);

}  // namespace tudp::policy::train_fixture
