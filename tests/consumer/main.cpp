// Uses the installed libraries: the task registry, the robot from the installed assets, one episode.
#include <iostream>

#include "tasks/env.h"
#include "tasks/registry.h"

int main() {
  auto robot = std::make_shared<const tudp::sim::RobotModel>(
      tudp::sim::RobotModel::from_urdf_file(TUDP_ASSETS "/panda/panda.urdf"));
  tudp::tasks::TaskEnv env(tudp::tasks::find_task("open_drawer"), robot);
  const auto episode = env.reset(0, tudp::Seed{7});
  std::cout << tudp::tasks::all_tasks().size() << " tasks; " << robot->joints().size() << " joints; "
            << (episode.placed ? "placed: " : "not placed: ") << episode.instructions.front() << "\n";
  return episode.placed ? 0 : 1;
}
