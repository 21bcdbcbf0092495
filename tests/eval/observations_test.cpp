// A rollout's observation of a state is the observation training loads for it from the dataset: the
// same colours, the same millimetre depth and the same points (round 7 of results/learning: with the
// renderer's continuous depth instead, a trained policy put the same state's grasp 2 cm off); the
// object masks training can load are the task's own parts.
#include "eval/observations.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "sim/renderer.h"
#include "tasks/dataset.h"
#include "tasks/demo.h"
#include "tasks/generate.h"
#include "tasks/registry.h"
#include "tests/sim/test_assets.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

TEST(ObservationsTest, ALiveObservationIsWhatTheDatasetHoldsForTheSameState) {
  const fs::path data = fs::temp_directory_path() / ("tudp_observations_test_" + std::to_string(getpid()));
  fs::remove_all(data);
  tasks::GenerateOptions g;
  g.out = data;
  g.urdf = testing::panda_urdf();
  g.tasks = {"open_drawer"};
  g.episodes = 1;
  g.write.image_size = 48;
  g.progress = false;
  tasks::generate_demos(g);
  auto robot =
      std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(testing::panda_urdf()));
  SampleOptions so;
  so.cameras = sim::default_camera_names();
  so.image_size = 48;
  so.object_ids_from = tasks::first_object_id(robot);
  const std::vector<policy::Sample> samples = load_training_samples(data, so);
  const tasks::Episode e = tasks::read_episode(tasks::episode_dir(data, "open_drawer", 0));
  ASSERT_EQ(samples.size() + 1, e.observations.size()) << "a sample per observation but the last";

  tasks::TaskEnv env(tasks::find_task("open_drawer"), robot);
  const auto demo = tasks::record_demo(env, e.meta.variation, e.meta.seed);
  ASSERT_TRUE(demo);
  sim::Renderer renderer;
  renderer.load(env.world());
  const sim::CameraRig rig = sim::make_camera_rig(so.cameras, so.image_size);
  for (size_t i = 0; i < samples.size(); ++i) {
    const policy::Sample& s = samples[i];
    env.world().restore_state(demo->states[static_cast<size_t>(e.observations[i].frame)]);
    std::vector<sim::CameraFrame> frames;
    renderer.render(env.world(), rig, frames);
    const policy::Observation live = observation_from_frames(
        frames, s.observation.gripper_history, s.observation.gripper_open, s.observation.instruction);
    ASSERT_EQ(live.cameras.size(), s.observation.cameras.size());
    for (size_t c = 0; c < live.cameras.size(); ++c) {
      const auto& a = live.cameras[c];
      const auto& b = s.observation.cameras[c];
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.rgb, b.rgb) << a.name << " at observation " << i;
      EXPECT_EQ(a.depth, b.depth) << a.name << " at observation " << i << ": the depth in the dataset's mm";
      ASSERT_EQ(a.points_W.size(), b.points_W.size());
      double worst = 0;
      for (size_t k = 0; k < a.points_W.size(); ++k)
        worst = std::max(worst, std::abs(static_cast<double>(a.points_W[k]) - b.points_W[k]));
      EXPECT_LT(worst, 1e-5) << a.name << " at observation " << i << ": points " << worst << " m apart";
      // the object mask (SampleOptions::object_ids_from) is the pixels of the task's own parts: the
      // chest, not the robot, the table or the floor
      ASSERT_EQ(b.object.size(), frames[c].mask.size());
      int wrong = 0, objects = 0;
      for (size_t k = 0; k < b.object.size(); ++k) {
        const std::int32_t id = frames[c].mask[k];
        const sim::PartInfo* part = id > 0 ? &env.world().part(sim::PartId{id - 1}) : nullptr;
        const bool own =
            part && part->kind != sim::PartKind::kRobotLink && part->name != "table" && part->name != "floor";
        wrong += (b.object[k] == 1) != own ? 1 : 0;
        objects += own ? 1 : 0;
      }
      EXPECT_EQ(wrong, 0) << a.name << " at observation " << i;
      if (a.name == "front") {
        EXPECT_GT(objects, 50) << "the chest is in the front camera's view";
      }
    }
  }
  fs::remove_all(data);
}

}  // namespace
}  // namespace tudp::eval
