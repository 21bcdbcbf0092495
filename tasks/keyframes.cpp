#include "tasks/keyframes.h"

namespace tudp::tasks {

void drop_adjacent_last(std::vector<int>& k) {
  if (k.size() > 1 && k[k.size() - 1] - 1 == k[k.size() - 2]) k.erase(k.end() - 2);
}

std::vector<int> discover_keyframes(const std::vector<sim::RobotFrame>& frames, double stop_speed) {
  const int n = static_cast<int>(frames.size());
  std::vector<int> keyframes;
  if (n == 0) return keyframes;
  auto open = [&](int i) { return frames[static_cast<size_t>(i)].gripper_open; };
  bool prev_open = open(0);
  int stopped_buffer = 0;
  for (int i = 0; i < n; ++i) {
    const bool second_to_last = i == n - 2;
    const bool gripper_unchanged =
        i >= 2 && i < n - 2 && open(i) == open(i + 1) && open(i) == open(i - 1) && open(i - 2) == open(i - 1);
    const bool slow = frames[static_cast<size_t>(i)].qd.cwiseAbs().maxCoeff() <= stop_speed;
    const bool stopped = stopped_buffer <= 0 && slow && !second_to_last && gripper_unchanged;
    stopped_buffer = stopped ? 4 : stopped_buffer - 1;
    const bool last = i == n - 1;
    if (i != 0 && (open(i) != prev_open || last || stopped)) keyframes.push_back(i);
    prev_open = open(i);
  }
  drop_adjacent_last(keyframes);
  return keyframes;
}

}  // namespace tudp::tasks
