#include "sim/recording.h"

namespace tudp::sim {

RobotFrame capture_frame(const World& world) {
  const RobotState s = world.robot_state();
  RobotFrame f;
  f.time_s = world.time_s();
  f.q = s.q;
  f.qd = s.qd;
  f.finger_q[0] = s.finger_q[0];
  f.finger_q[1] = s.finger_q[1];
  f.X_WT = world.tcp_pose();
  f.opening = s.finger_q[0] + s.finger_q[1];
  f.gripper_open = f.opening > 0.95 * 0.08;
  f.gripper_commanded_open = world.commanded_opening() > 0.04;
  return f;
}

void FrameRecorder::record(const World& world) {
  if (!frames_.empty() && frames_.back().time_s == world.time_s()) return;
  frames_.push_back(capture_frame(world));
}

ExecutionHooks FrameRecorder::hooks(std::function<bool(const World&)> stop) {
  ExecutionHooks h;
  h.on_control_step = [this](const World& w) { record(w); };
  h.stop = std::move(stop);
  return h;
}

}  // namespace tudp::sim
