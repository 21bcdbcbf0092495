// The probe's figures grouped by task, by keyframe (its place in the episode) and by variation, on
// samples and predictions written out by hand: no network, no simulator.
#include "policy/probe.h"

#include <gtest/gtest.h>

#include "sim/error.h"
#include "sim/quantile.h"

namespace tudp::policy {
namespace {

Sample sample(const std::string& task, int episode, int variation, double z) {
  Sample s;
  s.observation.task = task;
  s.observation.variation = variation;
  s.episode = episode;
  s.target.position = sim::Vec3(0.2, 0.0, z);
  return s;
}

PolicyOutput off_by(const Sample& s, double cm) {
  PolicyOutput o;
  o.action = s.target;
  o.action.position.z() += cm / 100.0;
  o.iterations = 4;
  return o;
}

TEST(ProbeTest, RowsPerKeyframeAndPerVariationSplitWhatTheTasksRowPools) {
  // two drawer episodes of three keyframes (variations 0 and 2) whose first keyframe is 8 / 10 cm
  // off and the rest 1 cm, and one episode of another task after them
  std::vector<Sample> samples;
  std::vector<PolicyOutput> predicted;
  const double err[2][3] = {{8, 1, 1}, {10, 1, 1}};
  for (int e = 0; e < 2; ++e) {
    for (int k = 0; k < 3; ++k) {
      samples.push_back(sample("open_drawer", e, 2 * e, 0.9 + 0.1 * k));
      predicted.push_back(off_by(samples.back(), err[e][k]));
    }
  }
  samples.push_back(sample("close_jar", 0, 1, 0.8));
  predicted.push_back(off_by(samples.back(), 3));

  const auto tasks = keyframe_errors(samples, predicted);
  ASSERT_EQ(tasks.size(), 3U);
  EXPECT_EQ(tasks[0].task, "close_jar");
  EXPECT_EQ(tasks[1].task, "open_drawer");
  EXPECT_EQ(tasks[1].samples, 6);
  EXPECT_NEAR(tasks[1].position_median_cm, 1.0, 1e-9) << "the pooled median hides the first keyframe";
  EXPECT_EQ(tasks[1].keyframe, -1);
  EXPECT_EQ(tasks[1].variation, -1);
  EXPECT_EQ(tasks[2].task, "all");
  EXPECT_EQ(tasks[2].samples, 7);

  const auto keyframes = keyframe_errors(samples, predicted, ProbeGroup::kKeyframe);
  ASSERT_EQ(keyframes.size(), 5U) << "close_jar 1, open_drawer 1-3, all";
  EXPECT_EQ(keyframes[0].task, "close_jar");
  EXPECT_EQ(keyframes[0].keyframe, 1);
  EXPECT_EQ(keyframes[1].task, "open_drawer");
  EXPECT_EQ(keyframes[1].keyframe, 1);
  EXPECT_EQ(keyframes[1].samples, 2);
  EXPECT_NEAR(keyframes[1].position_median_cm, 9.0, 1e-9) << "the first keyframes, 8 and 10 cm";
  EXPECT_EQ(keyframes[1].variation, -1);
  for (int k = 2; k <= 3; ++k) {
    EXPECT_EQ(keyframes[k].keyframe, k);
    EXPECT_NEAR(keyframes[k].position_median_cm, 1.0, 1e-9);
  }
  EXPECT_EQ(keyframes[4].task, "all");
  EXPECT_EQ(keyframes[4].keyframe, -1);
  EXPECT_EQ(keyframes[4].samples, 7);

  const auto variations = keyframe_errors(samples, predicted, ProbeGroup::kVariation);
  ASSERT_EQ(variations.size(), 4U) << "close_jar 1, open_drawer 0 and 2, all";
  EXPECT_EQ(variations[1].variation, 0);
  EXPECT_EQ(variations[2].variation, 2);
  EXPECT_EQ(variations[1].samples, 3);
  EXPECT_NEAR(variations[2].position_p90_cm, sim::quantile(std::vector<double>{10, 1, 1}, 0.9), 1e-9);
  EXPECT_EQ(variations[2].keyframe, -1);
}

TEST(ProbeTest, TheStartKeyframesAreTheSamplesAtTheStartPoseAlone) {
  // two drawer episodes of three keyframes whose first is 8 / 10 cm off, the rest 1 cm; a close_jar
  // episode's second keyframe (not at the start) 20 cm off, and its first 3 cm
  std::vector<Sample> samples;
  std::vector<PolicyOutput> predicted;
  const double err[2][3] = {{8, 1, 1}, {10, 1, 1}};
  auto add = [&](Sample s, int keyframe, double cm) {
    s.observation.gripper_history.assign(static_cast<size_t>(keyframe) + 1, sim::Pose::Identity());
    samples.push_back(s);
    predicted.push_back(off_by(s, cm));
  };
  for (int e = 0; e < 2; ++e) {
    for (int k = 0; k < 3; ++k) add(sample("open_drawer", e, 0, 0.9 + 0.1 * k), k, err[e][k]);
  }
  add(sample("close_jar", 0, 1, 0.8), 0, 3);
  add(sample("close_jar", 0, 1, 0.9), 1, 20);

  const auto first = start_keyframe_errors(samples, predicted);
  ASSERT_EQ(first.size(), 3U);
  EXPECT_EQ(first[0].task, "close_jar");
  EXPECT_EQ(first[0].samples, 1);
  EXPECT_NEAR(first[0].position_median_cm, 3.0, 1e-9);
  EXPECT_EQ(first[1].task, "open_drawer");
  EXPECT_EQ(first[1].samples, 2);
  EXPECT_NEAR(first[1].position_median_cm, 9.0, 1e-9);
  EXPECT_EQ(first[2].task, "all");
  EXPECT_EQ(first[2].samples, 3);
  // the same figures as keyframe_errors over the start samples copied out
  std::vector<Sample> starts;
  std::vector<PolicyOutput> outputs;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!at_episode_start(samples[i].observation)) continue;
    starts.push_back(samples[i]);
    outputs.push_back(predicted[i]);
  }
  const auto copied = keyframe_errors(starts, outputs);
  ASSERT_EQ(copied.size(), first.size());
  for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(to_json(first[i]), to_json(copied[i])) << first[i].task;

  // no start sample: no rows; predictions that do not match the samples: named
  EXPECT_TRUE(start_keyframe_errors({samples.back()}, {predicted.back()}).empty());
  try {
    start_keyframe_errors(samples, {predicted.front()});
    ADD_FAILURE() << "one prediction for eight samples accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "start_keyframe_errors: 1 predictions for 8 samples");
  }
}

TEST(ProbeTest, TheGroupIsOneOfThreeNames) {
  for (ProbeGroup g : {ProbeGroup::kTask, ProbeGroup::kKeyframe, ProbeGroup::kVariation}) {
    EXPECT_EQ(parse_probe_group(to_string(g)), g);
  }
  try {
    parse_probe_group("episode");
    ADD_FAILURE() << "group 'episode' accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "probe group 'episode': expected one of task, keyframe, variation");
  }
}

}  // namespace
}  // namespace tudp::policy
