// One parametrized test over every registered task (STYLE.md, after ManiSkill): every variation
// instantiates, instructions match their templates, nothing is solved at reset, an episode is a pure
// function of (variation, seed), and the scripted demo succeeds with PerAct's keyframe counts.
#include <gtest/gtest.h>

#include <regex>

#include "sim/renderer.h"
#include "tasks/demo.h"
#include "tasks/registry.h"
#include "tests/sim/test_assets.h"

namespace tudp::tasks {
namespace {

std::shared_ptr<const sim::RobotModel> panda() {
  static const auto model =
      std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(testing::panda_urdf()));
  return model;
}

class TaskTest : public ::testing::TestWithParam<std::string> {
 protected:
  const Task& task() const { return find_task(GetParam()); }
};

TEST_P(TaskTest, EveryVariationInstantiatesUnsolvedWithItsInstructions) {
  TaskEnv env(task(), panda());
  ASSERT_FALSE(task().templates().empty());
  for (int v = 0; v < task().variations(); ++v) {
    const auto templates = task().variation_templates(v);
    ASSERT_EQ(templates.size(), task().templates().size()) << "variation " << v;
    const EpisodeInfo info = env.reset(v, Seed{static_cast<std::uint64_t>(7000 + v)});
    EXPECT_TRUE(info.placed) << "variation " << v << ": " << info.placement_problem;
    EXPECT_FALSE(env.evaluate().success) << "variation " << v << " is solved at reset";
    ASSERT_EQ(info.instructions.size(), templates.size());
    for (size_t i = 0; i < templates.size(); ++i) {
      // a template's {} become words; nothing else changes
      std::string pattern;
      for (char c : templates[i]) {
        if (std::string_view(".^$|()[]*+?\\").find(c) != std::string_view::npos) pattern += '\\';
        pattern += c;
      }
      pattern = std::regex_replace(pattern, std::regex("\\{\\}"), "[a-z0-9 ,]+");
      EXPECT_TRUE(std::regex_match(info.instructions[i], std::regex(pattern)))
          << "'" << info.instructions[i] << "' does not match '" << templates[i] << "'";
      EXPECT_EQ(info.instructions[i].find("{}"), std::string::npos);
    }
  }
}

TEST_P(TaskTest, SameVariationAndSeedGiveTheSameEpisode) {
  TaskEnv a(task(), panda()), b(task(), panda());
  const int v = task().variations() - 1;
  a.reset(v, Seed{31});
  b.reset(0, Seed{32});  // b has done something else first
  b.reset(v, Seed{31});
  EXPECT_EQ(a.world().save_state(), b.world().save_state());
  // and the same first observation, byte for byte
  sim::Renderer renderer;
  const sim::CameraRig rig = sim::make_camera_rig(sim::default_camera_names(), 64);
  std::vector<sim::CameraFrame> fa, fb;
  renderer.load(a.world());
  renderer.render(a.world(), rig, fa);
  renderer.load(b.world());
  renderer.render(b.world(), rig, fb);
  ASSERT_EQ(fa.size(), 4U);
  for (size_t c = 0; c < fa.size(); ++c) {
    EXPECT_EQ(fa[c].rgb, fb[c].rgb) << fa[c].camera;
    EXPECT_EQ(fa[c].depth, fb[c].depth) << fa[c].camera;
    EXPECT_EQ(fa[c].mask, fb[c].mask) << fa[c].camera;
  }
  const auto other = (a.reset(v, Seed{33}), a.world().save_state());
  b.reset(v, Seed{31});
  EXPECT_NE(other, b.world().save_state()) << "another seed gives another scene";
  // a whole demo in between changes nothing either (nothing of an episode leaks into the next)
  const auto before = b.world().save_state();
  record_demo(b, v, Seed{35});
  b.reset(v, Seed{31});
  EXPECT_EQ(before, b.world().save_state());
}

TEST_P(TaskTest, ScriptedDemoSucceedsWithPerActKeyframes) {
  TaskEnv env(task(), panda());
  int first_try = 0, solved = 0;
  double keyframes = 0;
  for (int i = 0; i < 20; ++i) {
    const int v = i % task().variations();
    std::vector<std::string> failures;
    const auto demo =
        record_demo(env, v, Seed{static_cast<std::uint64_t>(100 + i)}, DemoOptions{}, &failures);
    for (const auto& f : failures) ADD_FAILURE() << "demo " << i << " (variation " << v << ") " << f;
    if (!demo) continue;
    ++solved;
    first_try += demo->tries == 1 ? 1 : 0;
    keyframes += static_cast<double>(demo->keyframes.size());
    EXPECT_TRUE(demo->keyframes_match_boundaries())
        << "demo " << i << ": keyframes and waypoint ends disagree";
    EXPECT_EQ(demo->keyframes.size(), demo->keyframe_actions.size());
    EXPECT_EQ(demo->frames.size(), demo->states.size());
  }
  EXPECT_GE(first_try, 19) << "scripted demos must succeed on at least 19 of 20 seeds";
  ASSERT_GT(solved, 0);
  const double mean = keyframes / solved;
  EXPECT_NEAR(mean, task().reference_keyframes(), 0.3 * task().reference_keyframes())
      << "keyframes per demo against PerAct's data";
}

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const Task* t : all_tasks()) names.push_back(t->name());
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllTasks, TaskTest, ::testing::ValuesIn(task_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace tudp::tasks
