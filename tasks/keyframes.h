// Keyframes of a demonstration: PerAct's heuristic over frames recorded at the control rate.
// Frame i > 0 is a keyframe if the gripper's open state changed at i, or i is the last frame, or the
// arm stopped there: every joint velocity |v| <= stop_speed, the gripper state unchanged over frames
// i-2..i+1, i not the second-to-last frame, and no stop in the previous 4 frames. If the last two
// keyframes are adjacent, the earlier is dropped.
#pragma once

#include <vector>

#include "sim/recording.h"

namespace tudp::tasks {

std::vector<int> discover_keyframes(const std::vector<sim::RobotFrame>& frames, double stop_speed = 0.1);

// the same end rule applied to a list of frame indices (for waypoint boundaries)
void drop_adjacent_last(std::vector<int>& keyframes);

}  // namespace tudp::tasks
