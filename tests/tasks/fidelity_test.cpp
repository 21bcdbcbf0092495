// Faithfulness to RLBench (PerAct's fork) where a comparison with published numbers depends on it:
// every task's instructions equal those RLBench's task files return, word for word, for every
// variation (a table written from those files, so that a later change cannot drift); and the success
// semantics RLBench's conditions have (an ordered condition set, a proximity sensor that detects any
// part of an object, a joint condition on |q - q0|).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <map>

#include "tasks/env.h"
#include "tasks/registry.h"
#include "tests/sim/test_assets.h"

namespace tudp::tasks {
namespace {

std::shared_ptr<const sim::RobotModel> panda() {
  static const auto model =
      std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(testing::panda_urdf()));
  return model;
}

// rlbench/const.py's colours, by name, in its order
const std::vector<std::string> kColors = {"red",  "maroon",  "lime",   "green", "blue",   "navy",  "yellow",
                                          "cyan", "magenta", "silver", "gray",  "orange", "olive", "purple",
                                          "teal", "azure",   "violet", "rose",  "black",  "white"};

// each "{}" in turn takes the next of `args` (the last one again when they run out)
std::string format(const std::string& templ, const std::vector<std::string>& args) {
  std::string out;
  size_t next = 0;
  for (size_t i = 0; i < templ.size(); ++i) {
    if (templ.compare(i, 2, "{}") == 0) {
      out += args.at(std::min(next++, args.size() - 1));
      ++i;
    } else {
      out += templ[i];
    }
  }
  return out;
}

struct RlbenchInstructions {
  std::vector<std::string> templates;                   // RLBench's, its %s / %d as {}
  std::function<std::vector<std::string>(int v)> args;  // what fills them for variation v
};

std::function<std::vector<std::string>(int)> from(std::vector<std::string> words) {
  return [words](int v) { return std::vector<std::string>{words.at(static_cast<size_t>(v))}; };
}
std::vector<std::string> color_of(int v) {
  return {kColors.at(static_cast<size_t>(v))};
}

// push_buttons.py: the colour list without red and lime, itertools.permutations(colors, 3),
// variation v = permutation v / 3 with 1 + v % 3 buttons; the first sentence, then ", then ..." per
// further button
std::vector<std::string> push_buttons_instructions(int v) {
  std::vector<std::string> palette;
  for (const auto& c : kColors)
    if (c != "red" && c != "lime") palette.push_back(c);
  std::vector<std::array<int, 3>> perms;
  const int n = static_cast<int>(palette.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        if (i != j && j != k && i != k) perms.push_back({i, j, k});
  const auto& p = perms.at(static_cast<size_t>(v / 3));
  auto name = [&](int k) { return palette[static_cast<size_t>(p[static_cast<size_t>(k)])]; };
  std::string a = "push the " + name(0) + " button", b = "press the " + name(0) + " button",
              c = "push down the button with the " + name(0) + " base";
  for (int k = 1; k < 1 + v % 3; ++k) {
    a += ", then push the " + name(k) + " button";
    b += ", then press the " + name(k) + " button";
    c += ", then the " + name(k) + " one";
  }
  return {a, b, c};
}

// place_cups.py: one list for a single cup, another for N > 1
std::vector<std::string> place_cups_instructions(int v) {
  if (v == 0) {
    return {"place 1 cup on the cup holder", "pick up one cup and put it on the mug tree",
            "move 1 mug from the table to the cup holder",
            "pick up one cup and slide its handle onto a spoke on the mug holder"};
  }
  const std::string n = std::to_string(v + 1);
  return {"place " + n + " cups on the cup holder", "pick up " + n + " cups and place them on the holder",
          "move " + n + " cups from the table to the mug tree",
          "pick up " + n + " mugs and slide their handles onto the cup holder spokes"};
}

// the table: rlbench/tasks/<name>.py's init_episode return values (branch peract)
const std::map<std::string, RlbenchInstructions>& rlbench() {
  static const std::map<std::string, RlbenchInstructions> t = {
      {"open_drawer",
       {{"open the {} drawer", "grip the {} handle and pull the {} drawer open", "slide the {} drawer open"},
        from({"bottom", "middle", "top"})}},
      {"turn_tap",
       {{"turn {} tap", "rotate the {} tap", "grasp the {} tap and turn it"}, from({"left", "right"})}},
      {"slide_block_to_color_target",
       {{"slide the block to {} target", "slide the block onto the {} square",
         "push the block until it is sitting on top of the {} target", "slide the block towards the {} plane",
         "cover the {} target with the block by pushing the block in its direction"},
        from({"green", "blue", "pink", "yellow"})}},
      {"stack_blocks",
       {{"stack {} {} blocks", "place {} of the {} cubes on top of each other",
         "pick up and set down {} {} blocks on top of each other", "build a tall tower out of {} {} cubes",
         "arrange {} {} blocks in a vertical stack on the table top", "set {} {} cubes on top of each other"},
        [](int v) {
          return std::vector<std::string>{std::to_string(2 + v % 3), kColors.at(static_cast<size_t>(v / 3))};
        }}},
      {"close_jar",
       {{"close the {} jar", "screw on the {} jar lid",
         "grasping the lid, lift it from the table and use it to seal the {} jar",
         "pick up the lid from the table and put it on the {} jar"},
        color_of}},
      {"reach_and_drag",
       {{"use the stick to drag the cube onto the {} target",
         "pick up the stick and use it to push or pull the cube onto the {} target",
         "drag the block towards the {} square on the table top",
         "grasping the stick by one end, pick it up and use the its other end to move the block onto the {} "
         "target"},
        color_of}},
      {"sweep_to_dustpan_of_size",
       {{"sweep dirt to the {} dustpan", "sweep the dirt up into the {} dustpan",
         "use the broom to brush the dirt into the {} dustpan", "clean up the dirt with the {} pan"},
        from({"tall", "short"})}},
      {"meat_off_grill",
       {{"take the {} off the grill", "pick up the {} and place it next to the grill",
         "remove the {} from the grill and set it down to the side"},
        from({"chicken", "steak"})}},
      {"place_wine_at_rack_location",
       {{"stack the wine bottle to the {} of the rack", "slide the bottle onto the {} part of the rack",
         "put the wine on the {}", "leave the wine on the {} section of the shelf",
         "grasp the bottle and put it away on the {}"},
        from({"middle", "left", "right"})}},
      {"put_item_in_drawer",
       {{"put the item in the {} drawer", "put the block away in the {} drawer",
         "open the {} drawer and place the block inside of it", "leave the block in the {} drawer"},
        from({"bottom", "middle", "top"})}},
      {"put_money_in_safe",
       {{"put the money away in the safe on the {} shelf", "leave the money on the {} shelf on the safe",
         "place the stack of bank notes on the {} shelf of the safe"},
        from({"bottom", "middle", "top"})}},
      {"put_groceries_in_cupboard",
       {{"put the {} in the cupboard", "pick up the {} and place it in the cupboard",
         "move the {} to the bottom shelf", "put away the {} in the cupboard"},
        from({"crackers", "chocolate jello", "strawberry jello", "soup", "tuna", "spam", "coffee", "mustard",
              "sugar"})}},
      {"insert_onto_square_peg",
       {{"put the ring on the {} spoke", "slide the ring onto the {} colored spoke",
         "place the ring onto the {} spoke"},
        color_of}},
      {"light_bulb_in",
       {{"screw in the {} light bulb", "screw the light bulb from the {} holder into the lamp",
         "pick up the light bulb from the {} stand, lift it up to just above the lamp, then screw it down "
         "into "
         "the lamp in a clockwise fashion",
         "put the light bulb from the {} casing into the lamp"},
        color_of}},
      {"stack_cups",
       {{"stack the other cups on top of the {} cup", "place two of the cups onto the odd cup out",
         "put the remaining two cups on top of the {} cup", "pick up and set the cups down into the {} cup",
         "create a stack of cups with the {} cup as its base",
         "keeping the {} cup on the table, stack the other two onto it"},
        color_of}},
      {"place_shape_in_shape_sorter",
       {{"put the {} in the shape sorter", "pick up the {} and put it in the sorter",
         "place the {} into its slot in the shape sorter", "slot the {} into the shape sorter"},
        from({"cube", "cylinder", "triangular prism", "star", "moon"})}},
      {"push_buttons", {{}, {}}},
      {"place_cups", {{}, {}}},
  };
  return t;
}

std::vector<std::string> expected_instructions(const std::string& task, int v) {
  if (task == "push_buttons") return push_buttons_instructions(v);
  if (task == "place_cups") return place_cups_instructions(v);
  const RlbenchInstructions& r = rlbench().at(task);
  std::vector<std::string> out;
  for (const auto& t : r.templates) out.push_back(format(t, r.args(v)));
  return out;
}

TEST(RlbenchFidelity, EveryTaskIsInTheTableAndTheCountsAreRlbenchs) {
  const std::map<std::string, int> variations = {{"open_drawer", 3},
                                                 {"turn_tap", 2},
                                                 {"push_buttons", 50},
                                                 {"slide_block_to_color_target", 4},
                                                 {"stack_blocks", 60},
                                                 {"close_jar", 20},
                                                 {"reach_and_drag", 20},
                                                 {"sweep_to_dustpan_of_size", 2},
                                                 {"meat_off_grill", 2},
                                                 {"place_wine_at_rack_location", 3},
                                                 {"put_item_in_drawer", 3},
                                                 {"put_money_in_safe", 3},
                                                 {"put_groceries_in_cupboard", 9},
                                                 {"insert_onto_square_peg", 20},
                                                 {"light_bulb_in", 20},
                                                 {"stack_cups", 20},
                                                 {"place_shape_in_shape_sorter", 5},
                                                 {"place_cups", 3}};
  ASSERT_EQ(all_tasks().size(), 18U);
  int total = 0;
  for (const Task* t : all_tasks()) {
    ASSERT_TRUE(rlbench().count(t->name())) << t->name() << " is not in the table";
    EXPECT_EQ(t->variations(), variations.at(t->name())) << t->name();
    total += t->variations();
  }
  EXPECT_EQ(total, 249);
}

TEST(RlbenchFidelity, EveryInstructionOfEveryVariationIsRlbenchsWordForWord) {
  for (const Task* t : all_tasks()) {
    for (int v = 0; v < t->variations(); ++v) {
      const auto expected = expected_instructions(t->name(), v);
      const auto got = t->instructions(v);
      ASSERT_EQ(got.size(), expected.size()) << t->name() << " variation " << v;
      for (size_t i = 0; i < got.size(); ++i)
        EXPECT_EQ(got[i], expected[i]) << t->name() << " variation " << v << " template " << i;
      // and the templates they come from are as many, their fill the same words
      EXPECT_EQ(t->variation_templates(v).size(), expected.size()) << t->name();
    }
  }
  // spot checks against strings as RLBench prints them
  EXPECT_EQ(find_task("stack_blocks").instructions(0)[0], "stack 2 red blocks");
  EXPECT_EQ(find_task("stack_blocks").instructions(5)[5], "set 4 maroon cubes on top of each other");
  EXPECT_EQ(find_task("push_buttons").instructions(2)[2],
            "push down the button with the maroon base, then the green one, then the blue one");
  EXPECT_EQ(find_task("place_cups").instructions(0)[1], "pick up one cup and put it on the mug tree");
}

// --- success semantics -------------------------------------------------------------------------

sim::PartId part(const sim::World& w, const std::string& name) {
  const auto p = w.find_part(name);
  if (!p) throw std::runtime_error("no part " + name);
  return *p;
}

TEST(RlbenchFidelity, PushButtonsWaitsForTheNextButtonOfTheOrder) {
  const Task& task = find_task("push_buttons");
  TaskEnv env(task, panda());
  env.reset(2, Seed{11});  // three buttons, in the order 0, 1, 2
  sim::World& w = env.world();
  std::array<sim::ArticulationId, 3> b;
  for (int i = 0; i < 3; ++i)
    b[static_cast<size_t>(i)] = w.part(part(w, "button" + std::to_string(i) + "/cap")).articulation;
  auto press = [&](int i) {
    w.set_joint_position(b[static_cast<size_t>(i)], 0, 0.006);
    task.update(w, env.scene());
    w.set_joint_position(b[static_cast<size_t>(i)], 0, 0.0);
    task.update(w, env.scene());
  };
  // out of order first: the second and the third button, then the second again
  press(1);
  press(2);
  press(1);
  Success s = task.evaluate(w, env.scene());
  EXPECT_FALSE(s.success);
  ASSERT_EQ(s.conditions.size(), 3U);
  EXPECT_FALSE(s.conditions[0].met);
  // then the order: progress waits for button 0, then moves on; an extra press in between is ignored
  press(0);
  EXPECT_TRUE(task.evaluate(w, env.scene()).conditions[0].met);
  press(2);
  EXPECT_FALSE(task.evaluate(w, env.scene()).conditions[1].met);
  press(1);
  press(0);
  EXPECT_FALSE(task.evaluate(w, env.scene()).success);
  press(2);
  s = task.evaluate(w, env.scene());
  EXPECT_TRUE(s.success) << "an out-of-order press followed by the order succeeds (RLBench's ConditionSet)";
}

// a body put at X_WB, the task evaluated there
bool solved_with(TaskEnv& env, const std::string& body, const Pose& X_WB) {
  sim::World& w = env.world();
  w.set_body_pose(w.part(part(w, body)).body, X_WB);
  return env.task().evaluate(w, env.scene()).success;
}

TEST(RlbenchFidelity, SlideBlockIsDetectedWhenAnyPartOfItIsOverTheTarget) {
  TaskEnv env(find_task("slide_block_to_color_target"), panda());
  for (int v = 0; v < 4; ++v) {
    env.reset(v, Seed{static_cast<std::uint64_t>(20 + v)});
    const sim::World& w = env.world();
    const char* names[] = {"green_target", "blue_target", "pink_target", "yellow_target"};
    const Pose X_WT = w.part_pose(part(w, names[v]));
    const Pose X_WB0 = w.part_pose(part(w, "block"));
    // the block on the table beside the target, its centre just outside the square (0.05 m half
    // width): half of the 5 cm block over it, then the whole block 1 cm clear of it
    const double z = X_WB0.translation().z() - X_WT.translation().z();
    const Pose half_over = X_WT * sim::make_pose(Vec3(0.051, 0, z));
    const Pose clear = X_WT * sim::make_pose(Vec3(0.05 + 0.025 + 0.01, 0, z));
    EXPECT_TRUE(solved_with(env, "block", half_over)) << "variation " << v << ": half over the target";
    EXPECT_FALSE(solved_with(env, "block", clear)) << "variation " << v << ": clear of the target";
    EXPECT_FALSE(solved_with(env, "block", X_WT * sim::make_pose(Vec3(0, 0, 0.06))))
        << "variation " << v << ": well above the target";
  }
}

TEST(RlbenchFidelity, ReachAndDragCubeIsDetectedWhenAnyPartOfItIsOverTheTarget) {
  TaskEnv env(find_task("reach_and_drag"), panda());
  env.reset(3, Seed{5});
  const sim::World& w = env.world();
  const Pose X_WT = w.part_pose(part(w, "target_square"));
  const double z = (X_WT.inverse() * w.part_pose(part(w, "cube")).translation()).z();  // resting height
  // the 6 cm cube's centre just outside the square (0.05 m half width)
  EXPECT_TRUE(solved_with(env, "cube", X_WT * sim::make_pose(Vec3(0, 0.051, z)))) << "half over the target";
  EXPECT_TRUE(solved_with(env, "cube", X_WT * sim::make_pose(Vec3(-0.07, 0, z)))) << "a third over it";
  EXPECT_FALSE(solved_with(env, "cube", X_WT * sim::make_pose(Vec3(0.09, 0, z)))) << "clear of the target";
}

TEST(RlbenchFidelity, SweepDirtIsDetectedWhenAnyPartOfItIsInThePan) {
  const Task& task = find_task("sweep_to_dustpan_of_size");
  TaskEnv env(task, panda());
  for (int v = 0; v < 2; ++v) {
    env.reset(v, Seed{50});
    sim::World& w = env.world();
    const Pose X_WP = w.part_pose(part(w, v == 0 ? "tall_dustpan" : "short_dustpan"));
    const sim::BodyId dirt = w.part(part(w, "dirt0")).body;
    // the pan's floor starts 2 cm in from its mouth (behind the lip); a 13 mm piece on the lip with
    // its centre 4 mm short of the floor reaches over it, one 1 cm short does not
    auto dirt0_in = [&](double x) {
      w.set_body_pose(dirt, X_WP * sim::make_pose(Vec3(x, 0, 0.006)));
      return task.evaluate(w, env.scene()).conditions.at(0).met;
    };
    EXPECT_TRUE(dirt0_in(0.02 - 0.004)) << "variation " << v;
    EXPECT_FALSE(dirt0_in(0.02 - 0.010)) << "variation " << v;
    EXPECT_TRUE(dirt0_in(0.06)) << "variation " << v;
  }
}

TEST(RlbenchFidelity, StackCupsCupsAreDetectedWhenAnyPartOfThemIsInTheBaseCup) {
  const Task& task = find_task("stack_cups");
  TaskEnv env(task, panda());
  env.reset(0, Seed{60});
  sim::World& w = env.world();
  const Pose X_WB = w.part_pose(part(w, "cup2"));  // the base cup
  auto put = [&](const std::string& cup, const Vec3& at_B) {
    w.set_body_pose(w.part(part(w, cup)).body, X_WB * sim::make_pose(at_B));
  };
  // both cups nested in the base cup (5 and 10 cm up), their axes 2 cm off its axis: their bottoms
  // (2.8 cm in radius) still reach over the base cup's axis
  put("cup1", Vec3(0.02, 0, 0.05));
  put("cup3", Vec3(0, -0.02, 0.10));
  EXPECT_TRUE(task.evaluate(w, env.scene()).success) << "off the axis, still in the base cup";
  put("cup3", Vec3(0.12, 0, 0.0));  // beside it on the table
  EXPECT_FALSE(task.evaluate(w, env.scene()).success) << "a cup beside the base cup";
}

TEST(RlbenchFidelity, TurnTapSucceedsTurnedEitherWay) {
  const Task& task = find_task("turn_tap");
  TaskEnv env(task, panda());
  for (int v = 0; v < 2; ++v) {
    env.reset(v, Seed{40});
    sim::World& w = env.world();
    const std::string handle = v == 0 ? "tap/left_handle" : "tap/right_handle";
    const sim::ArticulationId tap = w.part(part(w, handle)).articulation;
    const int link = w.part(part(w, handle)).link;
    w.set_joint_position(tap, link, -1.0);
    EXPECT_FALSE(task.evaluate(w, env.scene()).success);
    w.set_joint_position(tap, link, -1.7);
    EXPECT_TRUE(task.evaluate(w, env.scene()).success) << "variation " << v << " turned the other way";
    w.set_joint_position(tap, link, 1.7);
    EXPECT_TRUE(task.evaluate(w, env.scene()).success) << "variation " << v;
    w.set_joint_position(tap, 1 - link, 1.7);  // the other handle alone
    w.set_joint_position(tap, link, 0.0);
    EXPECT_FALSE(task.evaluate(w, env.scene()).success) << "variation " << v << ": the other handle";
  }
}

}  // namespace
}  // namespace tudp::tasks
