// Training and loading policies on a small real dataset: learning, checkpoints, resume, bad input.
#include "policy/train.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "eval/field_plot.h"
#include "eval/observations.h"
#include "policy/data.h"
#include "policy/field.h"
#include "policy/policy.h"
#include "policy/probe.h"
#include "policy/trainer.h"
#include "sim/error.h"
#include "tasks/generate.h"
#include "tests/sim/test_assets.h"

namespace tudp::policy {
namespace {

namespace fs = std::filesystem;

// the held-out floor (cm) of GeneralisesToValidationDemosItNeverSaw: the anchored readout measured 4.7 cm
// on the 5 val demos when the test was written, the absolute regression 10.2 cm
constexpr double kHeldOutFloorCm = 6.5;  // measured 4.7 cm (absolute: 10.2 cm) on the 2-core machine

// 10 scripted demos of open_drawer, front and wrist cameras at 64 px, made once for the suite
const fs::path& dataset() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("tudp_train_test_data_" + std::to_string(getpid()));
    tasks::GenerateOptions o;
    o.out = d;
    o.urdf = testing::panda_urdf();
    o.tasks = {"open_drawer"};
    o.episodes = 10;
    o.workers = 2;
    o.write.image_size = 64;
    o.write.cameras = {"front", "wrist"};
    o.progress = false;
    tasks::generate_demos(o);
    return d;
  }();
  return dir;
}

// 5 scripted demos of open_drawer's val split (never trained on), same cameras and size
const fs::path& val_dataset() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("tudp_train_test_val_" + std::to_string(getpid()));
    tasks::GenerateOptions o;
    o.out = d;
    o.urdf = testing::panda_urdf();
    o.tasks = {"open_drawer"};
    o.split = tasks::Split::kVal;
    o.episodes = 5;
    o.workers = 2;
    o.write.image_size = 64;
    o.write.cameras = {"front", "wrist"};
    o.progress = false;
    tasks::generate_demos(o);
    return d;
  }();
  return dir;
}

PolicyConfig small_config(const std::string& method, int steps) {
  PolicyConfig c;
  c.model.cameras = {"front", "wrist"};
  c.model.image_size = 64;
  c.model.encoder_size = 32;
  c.train.method = method;
  c.train.steps = steps;
  c.train.batch = 16;
  c.train.lr = 1e-3;
  c.train.checkpoint_every = 1000000;
  c.train.log_every = 5;
  c.train.threads = 2;
  c.train.device = "cpu";
  return c;
}

std::vector<Sample> samples() {
  eval::SampleOptions o;
  o.cameras = {"front", "wrist"};
  o.image_size = 64;
  return eval::load_training_samples(dataset(), o);
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tudp_train_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

// the median distance (m) between predicted and demonstrated keyframe positions on the samples
double median_error(Policy& p, const std::vector<Sample>& data) {
  std::vector<double> errors;
  for (size_t i = 0; i < data.size(); ++i) {
    errors.push_back((p.act(data[i].observation, Seed{i}).action.position - data[i].target.position).norm());
  }
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2), errors.end());
  return errors[errors.size() / 2];
}

// Sample::focus on open_drawer: the approach's is the grasp that follows it (on the handle, a few cm
// off the approach); the grasp, which closes the gripper itself, and the pull after it have none
TEST(TrainTest, AnApproachKnowsWhereItsGraspWillBe) {
  const auto data = samples();
  int approaches = 0;
  for (const Sample& s : data) {
    if (s.observation.gripper_open && s.target.open()) {
      ASSERT_TRUE(s.focus.has_value()) << "an approach is followed by its grasp";
      const double d = (*s.focus - s.target.position).norm();
      EXPECT_GT(d, 0.01) << "the approach stands off the handle";
      EXPECT_LT(d, 0.3);
      ++approaches;
    } else {
      EXPECT_FALSE(s.focus.has_value()) << "a grasp or a pull";
    }
  }
  EXPECT_EQ(approaches, 10);
}

// A sample's past poses are what a rollout gives the policy at the same step (eval/rollout.cpp): the
// start pose, then the pose after each keyframe action. The approach (step 0) has the start alone,
// the grasp (step 1) [start, approach], the pull (step 2) [start, approach, grasp]
TEST(TrainTest, ASamplesPastPosesBeginAtTheEpisodeStartAsInARollout) {
  const auto data = samples();
  std::map<int, std::vector<const Sample*>> episodes;
  for (const Sample& s : data) episodes[s.episode].push_back(&s);
  ASSERT_EQ(episodes.size(), 10U);
  for (const auto& [k, list] : episodes) {
    ASSERT_EQ(list.size(), 3U) << "episode " << k;
    const sim::Pose start = list[0]->observation.gripper_history.at(0);
    for (size_t step = 0; step < list.size(); ++step) {
      const auto& h = list[step]->observation.gripper_history;
      ASSERT_EQ(h.size(), step + 1) << "episode " << k << ", step " << step;
      EXPECT_TRUE(h[0].isApprox(start)) << "episode " << k << ", step " << step << " begins at the start";
      if (step > 0) {
        // the pose after the previous step's action is that action's target, within the tracking
        EXPECT_LT((h[step].translation() - list[step - 1]->target.position).norm(), 0.01);
      }
    }
  }
}

TEST(TrainTest, LearnsTheKeyframePositionsOfTenDemos) {
  const auto data = samples();
  ASSERT_GE(data.size(), 30U) << "10 demos of 3 keyframes";
  // the baseline: 400 steps
  TrainOptions o;
  o.out = scratch("learn_ddpm");
  o.progress = false;
  const TrainReport d = train_policy(data, eval::task_vocabulary(), small_config("ddpm", 400), o);
  EXPECT_LT(d.last_loss, 0.5 * d.first_loss) << "the loss falls: " << d.first_loss << " -> " << d.last_loss;
  EXPECT_LT(median_error(*load_policy(d.checkpoint), data), 0.02)
      << "the baseline's median keyframe position error";
  // TUDP: 400 steps too, a tenth of them on the discrimination branch (its lambda is about 1
  // everywhere on these single-mode labels; phase 2 places the action), N = 10
  PolicyConfig c = small_config("tudp", 400);
  c.train.lr = 3e-3;
  c.tudp.phase1_fraction = 0.1;
  ASSERT_EQ(c.tudp.iterations, 10);
  o.out = scratch("learn_tudp");
  const TrainReport t = train_policy(data, eval::task_vocabulary(), c, o);
  EXPECT_LT(t.last_loss, 0.8 * t.first_loss)
      << "phase 2's loss falls: " << t.first_loss << " -> " << t.last_loss;
  EXPECT_LT(median_error(*load_policy(t.checkpoint), data), 0.02) << "TUDP's median keyframe position error";
}

// The held-out check: trained on 10 demos, probed on 5 val-split demos it never saw. The anchored,
// equivariant readout (the default) must place the keyframes of unseen chests closer than the old
// absolute regression, which memorises its demos, and within a floor measured when this test was
// written (see the figures in the assertion messages).
TEST(TrainTest, GeneralisesToValidationDemosItNeverSaw) {
  const auto data = samples();
  eval::SampleOptions so;
  so.cameras = {"front", "wrist"};
  so.image_size = 64;
  const auto val = eval::load_training_samples(val_dataset(), so);
  ASSERT_GE(val.size(), 15U) << "5 demos of 3 keyframes";
  auto trained = [&](const std::string& readout) {
    PolicyConfig c = small_config("tudp", 400);
    c.train.lr = 3e-3;
    c.tudp.phase1_fraction = 0.1;
    c.train.probe_every = 400;
    c.model.position_readout = readout;
    c.model.equivariant = readout == "anchored";
    TrainOptions o;
    o.out = scratch("heldout_" + readout);
    o.progress = false;
    o.validation = val;
    const TrainReport r = train_policy(data, eval::task_vocabulary(), c, o);
    EXPECT_TRUE(fs::exists(o.out / "probe.csv"));
    return r;
  };
  const TrainReport anchored = trained("anchored"), absolute = trained("absolute");
  ASSERT_FALSE(anchored.validation_errors.empty());
  ASSERT_FALSE(absolute.validation_errors.empty());
  const double a = anchored.validation_errors.back().position_median_cm;
  const double b = absolute.validation_errors.back().position_median_cm;
  EXPECT_LT(a, b) << "anchored " << a << " cm, absolute " << b << " cm on validation samples";
  EXPECT_LT(a, kHeldOutFloorCm) << "anchored " << a << " cm (absolute " << b << " cm)";
  // the probe predicts what the policy acts: the same figures from the saved checkpoint
  ProbeOptions po;
  po.batch = 64;
  po.seed = 0;
  const auto again = keyframe_errors(val, predict_samples(anchored.checkpoint, val, po));
  EXPECT_NEAR(again.back().position_median_cm, a, 1e-3) << "probe of the checkpoint = training's probe";
  // resuming the finished run probes its last step again: the same figures (what a sweep's done.json
  // carries), probe.csv as it was
  auto text = [](const fs::path& f) {
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const fs::path dir = anchored.checkpoint.parent_path();
  const std::string probes = text(dir / "probe.csv");
  PolicyConfig c = small_config("tudp", 400);
  c.train.lr = 3e-3;
  c.tudp.phase1_fraction = 0.1;
  c.train.probe_every = 400;
  TrainOptions o;
  o.out = dir;
  o.progress = false;
  o.validation = val;
  o.resume = true;
  const TrainReport resumed = train_policy(data, eval::task_vocabulary(), c, o);
  EXPECT_EQ(resumed.steps, 0);
  ASSERT_EQ(resumed.validation_errors.size(), anchored.validation_errors.size());
  EXPECT_EQ(resumed.validation_errors.back().position_median_cm, a);
  ASSERT_FALSE(resumed.train_errors.empty());
  EXPECT_EQ(resumed.train_errors.back().position_median_cm, anchored.train_errors.back().position_median_cm);
  EXPECT_EQ(text(dir / "probe.csv"), probes);
}

// a checkpoint written before a setting existed loads as what it was trained with, not as today's default
TEST(TrainTest, OlderCheckpointsKeepTheSettingsTheyWereTrainedWith) {
  const nlohmann::json meta = {
      {"config",
       {{"model", {{"width", 64}}}, {"tudp", nlohmann::json::object()}, {"ddpm", nlohmann::json::object()}}}};
  const PolicyConfig c = config_from_json(checkpoint_config(meta), "old checkpoint");
  EXPECT_EQ(c.model.position_readout, "absolute");
  EXPECT_FALSE(c.model.equivariant);
  EXPECT_EQ(c.model.rotary_wavelengths, (std::vector<double>{2.0, 200.0}));
  EXPECT_EQ(c.model.anchor_stride, 8);
  EXPECT_EQ(c.model.geometry, "xyz");
  EXPECT_TRUE(c.model.history_anchors);
  EXPECT_FALSE(c.model.anchor_features);
  EXPECT_EQ(c.tudp.field_output, "direct");
  EXPECT_EQ(c.tudp.step, "field") << "checkpoints from before tudp.step iterate as they did";
  EXPECT_EQ(c.ddpm.prediction, "epsilon");
  // what a checkpoint records is kept
  nlohmann::json now = meta;
  now["config"]["model"]["anchor_stride"] = 4;
  now["config"]["model"]["geometry"] = "normals";
  EXPECT_EQ(config_from_json(checkpoint_config(now), "new").model.anchor_stride, 4);
  EXPECT_EQ(config_from_json(checkpoint_config(now), "new").model.geometry, "normals");
}

TEST(TrainTest, SaveLoadGivesIdenticalOutputsAndResumeEqualsOneRun) {
  const auto data = samples();
  const auto vocab = eval::task_vocabulary();
  for (const std::string method : {"tudp", "ddpm"}) {
    TrainOptions whole;
    whole.out = scratch("whole_" + method);
    whole.progress = false;
    const TrainReport a = train_policy(data, vocab, small_config(method, 12), whole);
    // a run stopped after step 7 (its last checkpoint at step 6), then resumed
    PolicyConfig c = small_config(method, 12);
    c.train.checkpoint_every = 3;
    TrainOptions part = whole;
    part.out = scratch("part_" + method);
    part.stop_after = 7;
    train_policy(data, vocab, c, part);
    part.stop_after = -1;
    part.resume = true;
    const TrainReport b = train_policy(data, vocab, c, part);
    EXPECT_EQ(b.steps, 6);
    EXPECT_NEAR(b.first_loss, a.first_loss, 1e-5 * a.first_loss) << method << ": from the kept curve";
    EXPECT_NEAR(b.last_loss, a.last_loss, 1e-5 * a.last_loss) << method;
    // resuming the finished run trains nothing and reports the run's figures from its curve
    const TrainReport again = train_policy(data, vocab, c, part);
    EXPECT_EQ(again.steps, 0);
    EXPECT_NEAR(again.first_loss, a.first_loss, 1e-5 * a.first_loss) << method;
    EXPECT_NEAR(again.last_loss, a.last_loss, 1e-5 * a.last_loss) << method;
    EXPECT_GT(again.ms_per_step, 0) << method;
    auto pa = load_policy(a.checkpoint), pa2 = load_policy(a.checkpoint), pb = load_policy(b.checkpoint);
    const Observation& o = data[3].observation;
    const auto x = pa->act(o, Seed{42}).action.to_array(), y = pa2->act(o, Seed{42}).action.to_array();
    const auto z = pb->act(o, Seed{42}).action.to_array();
    EXPECT_EQ(x, y) << method << ": the same checkpoint and seed give the same action";
    EXPECT_EQ(x, z) << method << ": the resumed run equals the uninterrupted one";
    EXPECT_NE(x, pa->act(o, Seed{43}).action.to_array()) << method << ": another seed, another draw";
  }
}

// the training samples as one batch, as train_policy holds them
nn::Batch sample_batch(const std::vector<Sample>& data, const ModelConfig& c) {
  std::vector<const Observation*> obs;
  std::vector<const sim::Action*> targets;
  for (const Sample& s : data) {
    obs.push_back(&s.observation);
    targets.push_back(&s.target);
  }
  return make_batch(obs, targets, eval::task_vocabulary(), c);
}

TEST(TrainTest, AugmentationMovesWhatItSaysAndNothingElse) {
  const auto data = samples();
  const PolicyConfig base = small_config("tudp", 1);
  const nn::Batch b = sample_batch(data, base.model);
  at::Generator gen = at::detail::createCPUGenerator(7);
  {
    // proprioception noise: every past position by at most history_noise_m per axis, nothing else
    PolicyConfig c = base;
    c.train.history_noise_m = 0.02;
    nn::Batch a = b.index(torch::arange(b.image.size(0)));
    augment_batch(a, c, gen);
    const torch::Tensor moved = (a.history - b.history).abs();
    const double bound = 0.02 / 0.5;  // normalised: the workspace is 1 m on each axis
    EXPECT_LE(moved.narrow(-1, 0, 3).max().item<double>(), bound + 1e-6);
    EXPECT_GT(moved.narrow(-1, 0, 3).mean().item<double>(), bound / 4) << "the noise is drawn, not zero";
    EXPECT_EQ(moved.narrow(-1, 3, moved.size(-1) - 3).max().item<double>(), 0.0) << "rotations and gripper";
    EXPECT_TRUE(torch::equal(a.target, b.target));
    EXPECT_TRUE(torch::equal(a.image, b.image));
  }
  {
    // a shift moves the scene's points, the past poses and the target of a row by one offset
    PolicyConfig c = base;
    c.train.shift_m = 0.1;
    nn::Batch a = b.index(torch::arange(b.image.size(0)));
    augment_batch(a, c, gen);
    const torch::Tensor d = a.target.narrow(1, 0, 2) - b.target.narrow(1, 0, 2);  // [B, 2]
    EXPECT_GT(d.abs().max().item<double>(), 0.01);
    EXPECT_LE(d.abs().max().item<double>(), 0.1 / 0.5 + 1e-6);
    const torch::Tensor dh = a.history.narrow(-1, 0, 2) - b.history.narrow(-1, 0, 2);  // [B, H, 2]
    EXPECT_LT((dh - d.unsqueeze(1)).abs().max().item<double>(), 1e-5);
    const torch::Tensor di = a.image.narrow(2, 3, 2) - b.image.narrow(2, 3, 2);  // [B, C, 2, S, S]
    EXPECT_LT((di - d.view({d.size(0), 1, 2, 1, 1})).abs().max().item<double>(), 1e-5);
    EXPECT_TRUE(torch::equal(a.history.narrow(-1, 2, 1), b.history.narrow(-1, 2, 1))) << "heights stay";
  }
}

TEST(TrainTest, TheWeightsAverageIsWhatCheckpointsPredictAndAResumeKeepsIt) {
  const auto data = samples();
  const auto vocab = eval::task_vocabulary();
  TrainOptions o;
  o.progress = false;
  o.out = scratch("ema_off");
  const TrainReport plain = train_policy(data, vocab, small_config("tudp", 12), o);
  PolicyConfig c = small_config("tudp", 12);
  c.train.ema = 0.8;
  o.out = scratch("ema_on");
  const TrainReport averaged = train_policy(data, vocab, c, o);
  // the average does not change training: its run's training weights are the plain run's
  Trainer a(small_config("tudp", 12), vocab.size(), torch::kCPU), b(c, vocab.size(), torch::kCPU);
  a.load(plain.checkpoint);
  b.load(averaged.checkpoint);
  const auto pa = a.tudp_net->parameters(), pb = b.tudp_net->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  bool all_equal = true;
  for (size_t i = 0; i < pa.size(); ++i) all_equal = all_equal && torch::equal(pa[i], pb[i]);
  EXPECT_TRUE(all_equal) << "the training weights of both runs";
  b.swap_average();
  bool any_differs = false;
  for (size_t i = 0; i < pa.size(); ++i) any_differs = any_differs || !torch::equal(pa[i], pb[i]);
  EXPECT_TRUE(any_differs) << "the average is not the last weights";
  // inference reads the average
  const Observation& obs = data[3].observation;
  const auto x = load_policy(plain.checkpoint)->act(obs, Seed{42}).action.to_array();
  const auto y = load_policy(averaged.checkpoint)->act(obs, Seed{42}).action.to_array();
  EXPECT_NE(x, y);
  // a run stopped and resumed keeps the average it had
  PolicyConfig parts = c;
  parts.train.checkpoint_every = 3;
  o.out = scratch("ema_parts");
  o.stop_after = 7;
  train_policy(data, vocab, parts, o);
  o.stop_after = -1;
  o.resume = true;
  const TrainReport resumed = train_policy(data, vocab, parts, o);
  EXPECT_EQ(load_policy(resumed.checkpoint)->act(obs, Seed{42}).action.to_array(), y);
}

TEST(TrainTest, BadInputIsRefusedWithTheShapes) {
  const auto data = samples();
  TrainOptions o;
  o.out = scratch("bad");
  o.progress = false;
  const TrainReport r = train_policy(data, eval::task_vocabulary(), small_config("tudp", 2), o);
  auto p = load_policy(r.checkpoint);
  Observation missing = data[0].observation;
  missing.cameras.pop_back();
  try {
    p->act(missing, Seed{1});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1 cameras, expected 2"), std::string::npos) << e.what();
  }
  Observation small = data[0].observation;
  small.cameras[0].size = 32;
  small.cameras[0].rgb.resize(32 * 32 * 3);
  try {
    p->act(small, Seed{1});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 64x64"), std::string::npos) << e.what();
  }
  // checkpoints: of another method, truncated, foreign
  LoadOptions want_ddpm;
  want_ddpm.method = "ddpm";
  EXPECT_THROW(load_policy(r.checkpoint, want_ddpm), InputError);
  const fs::path cut = o.out / "cut.ckpt";
  fs::copy_file(r.checkpoint, cut);
  fs::resize_file(cut, fs::file_size(cut) / 2);
  try {
    load_policy(cut);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
  }
  const fs::path foreign = o.out / "foreign.ckpt";
  std::ofstream(foreign) << "not a checkpoint";
  EXPECT_THROW(load_policy(foreign), InputError);
  EXPECT_THROW(load_policy(o.out / "missing.ckpt"), InputError);
  // resuming it with the position or the unified branch's output read another way
  PolicyConfig direct = small_config("tudp", 4);
  direct.tudp.field_output = "direct";
  direct.tudp.step = "field";  // a direct output has no point to step to
  TrainOptions resume = o;
  resume.resume = true;
  EXPECT_THROW(train_policy(data, eval::task_vocabulary(), direct, resume), InputError)
      << "the direct output cannot feed an anchored position";
  direct.model.position_readout = "absolute";
  try {
    train_policy(data, eval::task_vocabulary(), direct, resume);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("position_readout 'anchored', expected 'absolute'"),
              std::string::npos)
        << e.what();
  }
  PolicyConfig absolute = small_config("tudp", 4);
  absolute.model.position_readout = "absolute";
  const TrainReport r2 = train_policy(data, eval::task_vocabulary(), absolute, [&] {
    TrainOptions t = o;
    t.out = scratch("bad_absolute");
    return t;
  }());
  absolute.tudp.field_output = "direct";
  absolute.tudp.step = "field";
  TrainOptions resume2;
  resume2.out = r2.checkpoint.parent_path();
  resume2.progress = false;
  resume2.resume = true;
  try {
    train_policy(data, eval::task_vocabulary(), absolute, resume2);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field_output 'target', expected 'direct'"), std::string::npos)
        << e.what();
  }
}

TEST(TrainTest, EarlyTerminationReportsTheIterationsUsed) {
  // Whether a briefly trained field's steps fall below the default delta within N depends on the
  // training (they did with 6 tasks' vocabulary, not with 12's), so delta is set from the steps of
  // a full run: early termination must stop exactly at the first step shorter than delta.
  const auto data = samples();
  TrainOptions o;
  o.out = scratch("early");
  o.progress = false;
  const TrainReport r = train_policy(data, eval::task_vocabulary(), small_config("tudp", 200), o);
  auto act = [&](double delta, bool early) {
    LoadOptions l;
    l.iterations = 50;
    l.delta = delta;
    l.early_termination = early;
    return load_policy(r.checkpoint, l)->act(data[0].observation, Seed{5});
  };
  const PolicyOutput full = act(-1, false);
  EXPECT_EQ(full.iterations, 50);
  ASSERT_EQ(full.steps.size(), 50u);
  // a delta between the shortest and the longest step: the expected stop is known exactly
  const auto [lo, hi] = std::minmax_element(full.steps.begin(), full.steps.end());
  ASSERT_LT(*lo, *hi);
  const double delta = 0.5 * (*lo + *hi);
  const int expected = 1 + static_cast<int>(std::find_if(full.steps.begin(), full.steps.end(),
                                                         [&](double s) { return s < delta; }) -
                                            full.steps.begin());
  const PolicyOutput early = act(delta, true);
  EXPECT_EQ(early.iterations, expected);
  EXPECT_EQ(early.steps, std::vector<double>(full.steps.begin(), full.steps.begin() + expected))
      << "the same seed runs the same steps up to the stop";
  EXPECT_EQ(act(1e6, true).iterations, 1) << "every step is below a huge delta";
  EXPECT_EQ(act(0.0, true).iterations, 50) << "no step is below 0";
  EXPECT_LT(full.steps.back(), full.steps.front()) << "the field's steps shrink as it converges";
}

// The field figure reads the network over a plane through the label: the grid's centre is the label
// itself (an odd resolution around it), the ideal field there is 0 and v = 0.5 beyond v, each arrow
// points where -eps goes, the marked action is the one probe predicts with the same seed, and the
// baseline shows its first and last timestep
TEST(TrainTest, TheFieldFigureReadsTheNetworkOverAPlaneThroughTheLabel) {
  const auto data = samples();
  TrainOptions o;
  o.progress = false;
  PolicyConfig c = small_config("tudp", 40);
  c.tudp.phase1_fraction = 0.5;
  o.out = scratch("field_tudp");
  const TrainReport t = train_policy(data, eval::task_vocabulary(), c, o);
  FieldOptions fo;
  fo.resolution = 9;
  fo.half_width = 0.4;
  fo.seed = 3;
  const Sample& s = data[1];
  const VelocityField f = velocity_field(t.checkpoint, s, 1, fo);
  ASSERT_EQ(f.panels.size(), 3u) << "ideal, learned and score";
  EXPECT_EQ(f.method, "tudp");
  EXPECT_EQ(f.task, "open_drawer");
  EXPECT_DOUBLE_EQ(f.z, s.target.position.z());
  EXPECT_NEAR(f.x_hi - f.x_lo, 0.8, 1e-12);
  for (const FieldPanel& p : f.panels) {
    ASSERT_EQ(p.magnitude.size(), 81u) << p.title;
    ASSERT_EQ(p.move_x.size(), 81u) << p.title;
  }
  const FieldPanel& ideal = f.panels[0];
  EXPECT_LT(ideal.magnitude[40], 1e-5) << "the centre is the label";
  EXPECT_NEAR(ideal.magnitude[0], 0.5, 1e-5) << "0.4 m (0.8 units) from the label, the velocity limit";
  EXPECT_LT(ideal.move_x[40 + 4], 0.0) << "an iterate right of the label moves left";
  EXPECT_GT(ideal.move_x[40 - 4], 0.0) << "and one left of it moves right";
  EXPECT_GT(ideal.move_y[4], 0.0) << "one below it moves up";
  for (double v : f.panels[1].magnitude) EXPECT_LE(v, 0.5 + 1e-5) << "the target output stays within v";
  for (double v : f.panels[2].magnitude) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  ProbeOptions po;
  po.seed = 3;
  const auto predicted = predict_samples(t.checkpoint, {s}, po);
  EXPECT_EQ(f.predicted_x, predicted[0].action.position.x());
  EXPECT_EQ(f.predicted_y, predicted[0].action.position.y());
  EXPECT_EQ(f.iterations, predicted[0].iterations);
  // the figure and its files
  const std::string svg = eval::field_svg(f);
  EXPECT_NE(svg.find("TUDP: score s(x, y)"), std::string::npos);
  EXPECT_NE(svg.find("open_drawer, sample 1"), std::string::npos);
  EXPECT_GT(std::count(svg.begin(), svg.end(), '\n'), 3 * 81) << "every cell drawn";
  const fs::path stem = scratch("field_files") / "f";
  fs::create_directories(stem.parent_path());
  eval::write_field_files(f, stem);
  for (const char* ext : {".svg", ".png", ".json"})
    EXPECT_GT(fs::file_size(stem.string() + ext), 100u) << ext;
  std::ifstream png(stem.string() + ".png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_FALSE(fs::exists(stem.string() + ".partial.png"));
  EXPECT_THROW(velocity_field(t.checkpoint, s, 1, FieldOptions{2, 0, 0}), InputError);
  // the baseline: its first and last timestep
  o.out = scratch("field_ddpm");
  const TrainReport d = train_policy(data, eval::task_vocabulary(), small_config("ddpm", 10), o);
  const VelocityField g = velocity_field(d.checkpoint, s, 1, fo);
  ASSERT_EQ(g.panels.size(), 2u);
  EXPECT_EQ(g.panels[0].timestep, 99);
  EXPECT_EQ(g.panels[1].timestep, 0);
  EXPECT_EQ(g.iterations, 100);
}

// tudp.score_in_phase2: phase 2 adds the score loss (logged in curve.csv's score column) and so moves
// the score branch; by default (the paper's) phase 2 logs no score loss
TEST(TrainTest, TheScoreBranchTrainsInPhaseTwoOnlyWhenAskedTo) {
  const auto data = samples();
  auto phase2_scores = [&](bool on) {
    PolicyConfig c = small_config("tudp", 20);
    c.tudp.phase1_fraction = 0.5;
    c.tudp.score_in_phase2 = on;
    TrainOptions o;
    o.progress = false;
    o.out = scratch(on ? "score_on" : "score_off");
    train_policy(data, eval::task_vocabulary(), c, o);
    std::ifstream in(o.out / "curve.csv");
    std::string line;
    std::getline(in, line);  // the header
    std::vector<double> scores;
    while (std::getline(in, line)) {
      std::stringstream row(line);
      std::string step, phase, loss, score;
      std::getline(row, step, ',');
      std::getline(row, phase, ',');
      std::getline(row, loss, ',');
      std::getline(row, score, ',');
      if (phase == "2") scores.push_back(std::stod(score));
    }
    return scores;
  };
  const std::vector<double> off = phase2_scores(false), on = phase2_scores(true);
  ASSERT_FALSE(off.empty());
  ASSERT_EQ(on.size(), off.size());
  for (double v : off) EXPECT_EQ(v, 0.0);
  for (double v : on) EXPECT_GT(v, 0.0);
}

}  // namespace
}  // namespace tudp::policy
