// Recording the robot at the control rate (for demos and episode logs). A FrameRecorder plugs into
// ExecutionHooks::on_control_step; it reads the robot's state only and never renders.
#pragma once

#include <vector>

#include "sim/executor.h"

namespace tudp::sim {

// one recorded frame of the robot
struct RobotFrame {
  double time_s = 0.0;
  VecX q, qd;                    // (7) rad, rad/s
  double finger_q[2] = {0, 0};   // m
  Pose X_WT = Pose::Identity();  // the TCP
  double opening = 0.0;          // m between the pads
  bool gripper_open = true;      // PROTOCOL.md: open if the opening is above 95 % of its travel
  bool gripper_commanded_open = true;
};

RobotFrame capture_frame(const World& world);

class FrameRecorder {
 public:
  // records the world's robot unless the last frame is of the same instant (an action that took no step)
  void record(const World& world);
  // hooks that record every control step; `stop` is passed through
  ExecutionHooks hooks(std::function<bool(const World&)> stop = nullptr);
  const std::vector<RobotFrame>& frames() const { return frames_; }
  std::vector<RobotFrame>& frames() { return frames_; }

 private:
  std::vector<RobotFrame> frames_;
};

}  // namespace tudp::sim
