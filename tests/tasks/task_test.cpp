// One parametrized test over every registered task (STYLE.md, after ManiSkill): every variation
// instantiates, instructions match their templates, nothing is solved at reset, an episode is a pure
// function of (variation, seed), and the scripted demo succeeds with PerAct's keyframe counts.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <regex>

#include "sim/renderer.h"
#include "tasks/dataset.h"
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

// PerAct's keypose bounds over the real demos (world frame, m; TASKS.md section 4), the same frame as
// ours (table top at z = 0.752, the robot's base at (-0.30, 0, 0.752))
struct Bounds {
  Vec3 lo, hi;
};
const std::map<std::string, Bounds>& peract_bounds() {
  static const std::map<std::string, Bounds> b = {
      {"close_jar", {{-0.07, -0.34, 0.76}, {0.53, 0.40, 0.93}}},
      {"insert_onto_square_peg", {{-0.06, -0.41, 0.75}, {0.50, 0.38, 0.97}}},
      {"light_bulb_in", {{0.00, -0.38, 0.83}, {0.51, 0.39, 1.17}}},
      {"meat_off_grill", {{-0.05, -0.36, 1.05}, {0.43, 0.34, 1.20}}},
      {"open_drawer", {{0.10, -0.06, 0.91}, {0.37, 0.44, 1.23}}},
      {"place_shape_in_shape_sorter", {{-0.02, -0.37, 0.76}, {0.51, 0.40, 0.96}}},
      {"place_wine_at_rack_location", {{0.02, -0.42, 0.92}, {0.48, 0.21, 1.00}}},
      {"push_buttons", {{0.03, -0.35, 0.77}, {0.48, 0.35, 0.85}}},
      {"put_groceries_in_cupboard", {{-0.03, -0.52, 0.77}, {0.61, 0.41, 1.39}}},
      {"put_item_in_drawer", {{0.07, -0.23, 0.91}, {0.35, 0.48, 1.47}}},
      {"put_money_in_safe", {{-0.06, -0.27, 0.79}, {0.25, 0.41, 1.26}}},
      {"reach_and_drag", {{0.05, -0.36, 0.85}, {0.45, 0.36, 1.00}}},
      {"slide_block_to_color_target", {{-0.02, -0.39, 0.76}, {0.51, 0.38, 0.78}}},
      {"stack_blocks", {{-0.03, -0.40, 0.77}, {0.51, 0.41, 1.04}}},
      {"stack_cups", {{-0.03, -0.36, 0.87}, {0.47, 0.41, 1.07}}},
      {"sweep_to_dustpan_of_size", {{0.08, -0.30, 1.07}, {0.43, 0.30, 1.14}}},
      {"turn_tap", {{-0.01, -0.20, 0.88}, {0.39, 0.21, 0.90}}},
      {"place_cups", {{-0.13, -0.73, 0.79}, {0.53, 0.60, 1.65}}},
  };
  return b;
}

// How far our keyposes may lie outside PerAct's bounds: 2 cm anywhere (the bounds are the extremes
// of 100 demos, ours 20 other draws), more only where the task's header names the departure and why
struct BoundsDeparture {
  Vec3 lo = Vec3::Constant(0.02), hi = Vec3::Constant(0.02);
  std::string why;  // empty: no departure
};
BoundsDeparture bounds_departure(const std::string& task) {
  // each named in its task's header (keyposes against PerAct's bounds)
  static const std::map<std::string, BoundsDeparture> d = {
      {"sweep_to_dustpan_of_size",
       {Vec3::Constant(0.02), Vec3(0.04, 0.02, 0.02), "the scene spans 0.2 m and the yaw is free"}},
      {"put_item_in_drawer",
       {Vec3(0.05, 0.02, 0.02), Vec3::Constant(0.02),
        "the chest stands nearer the robot, the drawer pulled out"}},
      {"put_money_in_safe",
       {Vec3(0.02, 0.02, 0.04), Vec3(0.12, 0.02, 0.02), "the safe is low and stands farther from the robot"}},
      {"stack_cups", {Vec3(0.02, 0.02, 0.04), Vec3::Constant(0.02), "our 10 cm cups are grasped lower"}},
  };
  const auto it = d.find(task);
  return it == d.end() ? BoundsDeparture{} : it->second;
}

TEST_P(TaskTest, OracleKeyposesFallInsidePerActsBounds) {
  TaskEnv env(task(), panda());
  const Bounds b = peract_bounds().at(task().name());
  const BoundsDeparture dep = bounds_departure(task().name());
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (int k = 0; k < 20; ++k) {
    const Seed seed = episode_seed(Seed{0}, task().name(), Split::kTrain, k);
    const int v = episode_variation(seed, task().variations());
    const auto demo = record_demo(env, v, seed);
    if (!demo) continue;
    for (const sim::Action& a : demo->keyframe_actions) {
      lo = lo.cwiseMin(a.position);
      hi = hi.cwiseMax(a.position);
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(lo[i], b.lo[i] - dep.lo[i])
        << "axis " << i << ": lowest keypose " << lo[i] << " against PerAct's " << b.lo[i]
        << (dep.why.empty() ? "" : " (" + dep.why + ")");
    EXPECT_LE(hi[i], b.hi[i] + dep.hi[i])
        << "axis " << i << ": highest keypose " << hi[i] << " against PerAct's " << b.hi[i]
        << (dep.why.empty() ? "" : " (" + dep.why + ")");
  }
  std::cout << task().name() << " keyposes: lo " << lo.transpose() << " hi " << hi.transpose() << "\n";
}

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const Task* t : all_tasks()) names.push_back(t->name());
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllTasks, TaskTest, ::testing::ValuesIn(task_names()),
                         [](const auto& p) { return p.param; });

// DemoOptions::perturb_m on open_drawer: the approach moves (within the bound, the same way for the
// same seed), and the demo still grasps the handle where the plain demo does and opens the drawer
TEST(DemoTest, APerturbedApproachStillEndsOnTheHandle) {
  TaskEnv env(find_task("open_drawer"), panda());
  DemoOptions perturbed;
  perturbed.perturb_m = 0.03;
  int compared = 0;
  for (int i = 0; i < 6; ++i) {
    const int v = i % 3;
    const Seed seed{static_cast<std::uint64_t>(200 + i)};
    const auto plain = record_demo(env, v, seed);
    const auto moved = record_demo(env, v, seed, perturbed);
    ASSERT_TRUE(plain && moved) << "demo " << i;
    ASSERT_EQ(plain->tries, 1);
    if (moved->tries != 1) continue;  // another try is another scene
    ASSERT_EQ(plain->keyframe_actions.size(), 3U);
    ASSERT_EQ(moved->keyframe_actions.size(), 3U) << "demo " << i;
    const sim::Vec3 d = moved->keyframe_actions[0].position - plain->keyframe_actions[0].position;
    EXPECT_GT(d.norm(), 0.002) << "demo " << i << ": the approach moved";
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.03 + 0.005) << "demo " << i << ": within the bound";
    EXPECT_LT((moved->keyframe_actions[1].position - plain->keyframe_actions[1].position).norm(), 0.01)
        << "demo " << i << ": the grasp is where it was";
    const auto again = record_demo(env, v, seed, perturbed);
    ASSERT_TRUE(again);
    EXPECT_EQ(again->keyframe_actions[0].position, moved->keyframe_actions[0].position);
    ++compared;
  }
  EXPECT_GE(compared, 5) << "perturbed demos that succeeded on their first try";
}

// PerturbLabel::kIntended: the same perturbed execution (the same frames, the same later keyframes),
// but the approach's keyframe is labelled with the script's own approach, where the plain demo went
TEST(DemoTest, AnIntendedLabelIsTheScriptsApproachWhileTheFramesStayPerturbed) {
  TaskEnv env(find_task("open_drawer"), panda());
  DemoOptions executed;
  executed.perturb_m = 0.03;
  DemoOptions intended = executed;
  intended.perturb_label = PerturbLabel::kIntended;
  int compared = 0;
  for (int i = 0; i < 4; ++i) {
    const Seed seed{static_cast<std::uint64_t>(300 + i)};
    const auto plain = record_demo(env, i % 3, seed);
    const auto moved = record_demo(env, i % 3, seed, executed);
    const auto labelled = record_demo(env, i % 3, seed, intended);
    ASSERT_TRUE(plain && moved && labelled) << "demo " << i;
    if (plain->tries != 1 || moved->tries != 1) continue;  // another try is another scene
    ASSERT_EQ(labelled->frames.size(), moved->frames.size()) << "demo " << i << ": the same execution";
    EXPECT_EQ(labelled->frames.back().X_WT.translation(), moved->frames.back().X_WT.translation());
    ASSERT_EQ(labelled->keyframe_actions.size(), 3U);
    // where the plain demo's approach ended (its first waypoint; PerAct's rule may find more keyframes)
    const sim::Vec3 approach = plain->frames[static_cast<size_t>(plain->boundaries[0])].X_WT.translation();
    ASSERT_GT((moved->keyframe_actions[0].position - approach).norm(), 0.005)
        << "demo " << i << ": the approach was perturbed";
    EXPECT_LT((labelled->keyframe_actions[0].position - approach).norm(), 0.005)
        << "demo " << i << ": the label is the script's approach";
    for (size_t k = 1; k < 3; ++k)
      EXPECT_EQ(labelled->keyframe_actions[k].position, moved->keyframe_actions[k].position)
          << "demo " << i << ", keyframe " << k << ": later keyframes are what the robot did";
    ++compared;
  }
  EXPECT_GE(compared, 3) << "perturbed demos that succeeded on their first try";
}

}  // namespace
}  // namespace tudp::tasks
