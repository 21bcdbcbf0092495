// Training on a small real dataset (train_fixture.h): what it learns, on its demos and on val demos it
// never saw; checkpoints, resume and bad input are in checkpoint_test.cpp.
#include "policy/train.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "eval/curves.h"
#include "eval/field_plot.h"
#include "eval/observations.h"
#include "policy/data.h"
#include "policy/field.h"
#include "policy/policy.h"
#include "policy/probe.h"
#include "policy/trainer.h"
#include "sim/angles.h"
#include "sim/error.h"
#include "tests/policy/train_fixture.h"

namespace tudp::policy {
namespace {

namespace fs = std::filesystem;
using namespace train_fixture;

// the held-out floor (cm) of GeneralisesToValidationDemosItNeverSaw: the anchored readout measured 4.7 cm
// on the 5 val demos when the test was written, the absolute regression 10.2 cm
constexpr double kHeldOutFloorCm = 6.5;  // measured 4.7 cm (absolute: 10.2 cm) on the 2-core machine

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

// train.start_weight: the batches draw an episode's start samples that many times as often as the
// others; at 1 the draw is the uniform one of every run before the setting (a resume or a rerun of an
// older config draws the same batches); each step's rows are the same whenever they are drawn
TEST(TrainTest, AStartWeightDrawsTheEpisodesStartsThatMuchMoreOften) {
  // ten samples, the first two at an episode's start (the start pose alone in their history)
  std::vector<Sample> set(10);
  for (size_t i = 0; i < set.size(); ++i) {
    set[i].observation.gripper_history.assign(i < 2 ? 1 : 3, sim::Pose());
  }
  auto start_share = [&](const BatchDraw& draw) {
    int starts = 0, all = 0;
    for (int step = 0; step < 200; ++step) {
      for (const std::int64_t r : draw.rows(32, 7, step)) {
        EXPECT_GE(r, 0);
        EXPECT_LT(r, 10);
        starts += r < 2 ? 1 : 0;
        ++all;
      }
    }
    return static_cast<double>(starts) / all;
  };
  const BatchDraw uniform(set, 1.0), weighted(set, 4.0);
  // 2 of 10 samples; weighted 4 : 1, 8 of 16
  EXPECT_NEAR(start_share(uniform), 0.2, 0.03);
  EXPECT_NEAR(start_share(weighted), 0.5, 0.03);
  EXPECT_EQ(weighted.rows(32, 7, 5), weighted.rows(32, 7, 5));
  EXPECT_NE(weighted.rows(32, 7, 5), weighted.rows(32, 7, 6));
  EXPECT_NE(weighted.rows(32, 7, 5), weighted.rows(32, 8, 5));
  // the uniform draw is one Rng::below per row from the step's generator
  Rng rng(seed_hash(Seed{7}, "batch", {5}));
  std::vector<std::int64_t> before(32);
  for (auto& r : before) r = static_cast<std::int64_t>(rng.below(10));
  EXPECT_EQ(uniform.rows(32, 7, 5), before);
}

// a training handed its samples (an rvalue, as `train` and a plan's trainings do) lets them go once
// they are one batch, and trains as one that borrows them
TEST(TrainTest, MovedSamplesAreReleasedAndTrainTheSame) {
  const auto data = samples();
  const PolicyConfig c = small_config("ddpm", 5);
  TrainOptions o;
  o.progress = false;
  o.out = scratch("borrowed");
  const TrainReport borrowed = train_policy(data, eval::task_vocabulary(), c, o);
  std::vector<Sample> given = data;
  o.out = scratch("released");
  const TrainReport released = train_policy(std::move(given), eval::task_vocabulary(), c, o);
  EXPECT_TRUE(given.empty());  // NOLINT(bugprone-use-after-move): emptied on purpose
  EXPECT_EQ(released.steps, 5);
  EXPECT_EQ(released.first_loss, borrowed.first_loss);
  EXPECT_EQ(released.last_loss, borrowed.last_loss);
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
  const auto predicted = predict_samples(anchored.checkpoint, val, po);
  const auto again = keyframe_errors(val, predicted);
  EXPECT_NEAR(again.back().position_median_cm, a, 1e-3) << "probe of the checkpoint = training's probe";
  // the first keyframes alone: one per val episode, the same as the probe's of the checkpoint, in the
  // last row of curve.csv beside the medians of every sample
  ASSERT_FALSE(anchored.validation_first_errors.empty());
  const KeyframeErrors& first = anchored.validation_first_errors.back();
  EXPECT_EQ(first.task, "all");
  EXPECT_EQ(first.samples, 5) << "5 val demos";
  EXPECT_NEAR(start_keyframe_errors(val, predicted).back().position_median_cm, first.position_median_cm,
              1e-3);
  ASSERT_FALSE(anchored.train_first_errors.empty());
  EXPECT_GT(anchored.train_first_errors.back().samples, 0);
  // resuming the finished run probes its last step again: the same figures (what a sweep's done.json
  // carries), probe.csv as it was
  auto text = [](const fs::path& f) {
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const fs::path dir = anchored.checkpoint.parent_path();
  auto fields = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string x; std::getline(row, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
  };
  std::vector<std::string> rows;
  {
    std::ifstream in(dir / "curve.csv");
    for (std::string line; std::getline(in, line);) rows.push_back(line);
  }
  ASSERT_GE(rows.size(), 2U);
  EXPECT_EQ(rows[0],
            "step,phase,loss,score,noise,gripper,ms,train_pos_cm,val_pos_cm,train_first_pos_cm,"
            "val_first_pos_cm");
  const std::vector<std::string> last = fields(rows.back());
  ASSERT_EQ(last.size(), 11U) << rows.back();
  EXPECT_NEAR(std::stod(last[8]), a, 1e-3);
  EXPECT_NEAR(std::stod(last[10]), first.position_median_cm, 1e-3);
  EXPECT_EQ(fields(rows[1]).size(), 11U) << "an unprobed step: " << rows[1];
  // a curve of the columns before the first keyframes' (9) resumes: its rows kept, today's header
  {
    std::ofstream out(dir / "curve.csv");
    out << "step,phase,loss,score,noise,gripper,ms,train_pos_cm,val_pos_cm\n";
    for (size_t i = 1; i < rows.size(); ++i) {
      const std::vector<std::string> f = fields(rows[i]);
      for (size_t k = 0; k < 9; ++k) out << f[k] << (k < 8 ? "," : "\n");
    }
  }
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
  ASSERT_FALSE(resumed.validation_first_errors.empty());
  EXPECT_EQ(resumed.validation_first_errors.back().position_median_cm, first.position_median_cm);
  std::ifstream kept(dir / "curve.csv");
  std::string header, row;
  std::getline(kept, header);
  EXPECT_EQ(header, rows[0]);
  std::getline(kept, row);
  EXPECT_EQ(fields(row).size(), 9U) << "the old rows as they were: " << row;
  eval::write_training_plots(dir);  // both widths in one curve
  EXPECT_TRUE(fs::exists(dir / "curve_error.svg"));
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
  {
    // without the samples' object masks the objects' augmentation is refused, not skipped
    PolicyConfig c = base;
    c.train.object_yaw_deg = 10;
    nn::Batch a = b.index(torch::arange(b.image.size(0)));
    EXPECT_THROW(augment_batch(a, c, gen), InputError);
  }
}

// eval::SampleOptions::encode_for (what a training reads): the cameras as the model reads them in
// place of their pixels, the same batch to the bit, the same training, and no other model reads them
TEST(TrainTest, SamplesEncodedAsTheyAreReadMakeTheSameBatchAndTheSameTraining) {
  PolicyConfig c = small_config("tudp", 4);
  c.train.object_yaw_deg = 20;  // the object masks are read and used
  c.train.object_shift_m = 0.05;
  eval::SampleOptions so = sample_options(true);
  const auto raw = eval::load_training_samples(dataset(), so);
  so.encode_for = c.model;
  auto encoded = eval::load_training_samples(dataset(), so);
  ASSERT_EQ(encoded.size(), raw.size());
  const Observation& first = encoded.front().observation;
  EXPECT_EQ(first.encoded.encoder_size, 32);
  EXPECT_EQ(first.encoded.image.size(), 2U * 6 * 32 * 32);
  EXPECT_EQ(first.encoded.object.size(), 2U * 32 * 32);
  ASSERT_EQ(first.cameras.size(), 2U);
  EXPECT_EQ(first.cameras[1].name, "wrist");
  EXPECT_TRUE(first.cameras[0].rgb.empty() && first.cameras[0].points_W.empty() &&
              first.cameras[0].depth.empty() && first.cameras[0].object.empty());
  EXPECT_EQ(first.instruction, raw.front().observation.instruction);

  const nn::Batch a = sample_batch(raw, c.model), b = sample_batch(encoded, c.model);
  EXPECT_TRUE(torch::equal(a.image, b.image));
  ASSERT_TRUE(a.object.defined() && b.object.defined());
  EXPECT_TRUE(torch::equal(a.object, b.object));
  EXPECT_GT(b.object.sum().item<int64_t>(), 0);  // the drawer's pixels are there
  EXPECT_TRUE(torch::equal(a.history, b.history));
  EXPECT_TRUE(torch::equal(a.words, b.words));
  EXPECT_TRUE(torch::equal(a.target, b.target));

  // another encoder size, or another workspace, refuses them by name
  ModelConfig other = c.model;
  other.encoder_size = 16;
  try {
    sample_batch(encoded, other);
    ADD_FAILURE() << "a model of encoder_size 16 read samples encoded for 32";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("encoder_size 32"), std::string::npos) << e.what();
  }
  other = c.model;
  other.workspace_hi.z() += 0.1;
  EXPECT_THROW(sample_batch(encoded, other), InputError);

  // trained from them, released as their rows are written: the same checkpoint, byte for byte
  TrainOptions o;
  o.progress = false;
  o.out = scratch("from_pixels");
  const TrainReport from_pixels = train_policy(raw, eval::task_vocabulary(), c, o);
  o.out = scratch("from_encoded");
  const TrainReport from_encoded = train_policy(std::move(encoded), eval::task_vocabulary(), c, o);
  EXPECT_EQ(from_encoded.last_loss, from_pixels.last_loss);
  EXPECT_TRUE(file_bytes(from_encoded.checkpoint) == file_bytes(from_pixels.checkpoint));

  // released pixels are not read as an image
  Observation gone = raw.front().observation;
  release_images(gone);
  EXPECT_TRUE(gone.cameras[0].rgb.empty());
  EXPECT_THROW(check_observation(gone, c.model.cameras, c.model.image_size), InputError);
  Sample encoded_gone = raw.front();
  encode_cameras(encoded_gone.observation, c.model);
  release_images(encoded_gone.observation);
  EXPECT_THROW(sample_batch({encoded_gone}, c.model), InputError);
}

// train.object_yaw_deg and object_shift_m: on the rows at an episode's start the objects' points turn
// rigidly and shift, the target (position and rotation) with them; the robot's, the table's and the
// floor's points, the heights, the past poses and every later row stay
TEST(TrainTest, TheObjectsAugmentationMovesTheObjectsAndTheTargetAlone) {
  const auto data = eval::load_training_samples(dataset(), sample_options(true));
  PolicyConfig c = small_config("tudp", 1);
  c.train.object_yaw_deg = 30;
  c.train.object_shift_m = 0.05;
  const nn::Batch b = sample_batch(data, c.model);
  ASSERT_TRUE(b.object.defined());
  ASSERT_TRUE(b.at_start.defined());
  const int64_t B = b.image.size(0);
  ASSERT_EQ(b.at_start.sum().item<int64_t>(), 10) << "one start per episode";
  at::Generator gen = at::detail::createCPUGenerator(11);
  nn::Batch a = b.index(torch::arange(B));
  augment_batch(a, c, gen);
  EXPECT_TRUE(torch::equal(a.history, b.history));
  EXPECT_TRUE(torch::equal(a.image.narrow(2, 0, 3), b.image.narrow(2, 0, 3))) << "colours stay";
  EXPECT_TRUE(torch::equal(a.image.select(2, 5), b.image.select(2, 5))) << "heights stay";
  int turned = 0;
  for (int64_t i = 0; i < B; ++i) {
    const torch::Tensor before = b.image[i].narrow(1, 3, 2).permute({0, 2, 3, 1}).reshape({-1, 2});
    const torch::Tensor after = a.image[i].narrow(1, 3, 2).permute({0, 2, 3, 1}).reshape({-1, 2});
    const torch::Tensor on = b.object[i].reshape({-1});
    if (!b.at_start[i].item<bool>()) {
      EXPECT_TRUE(torch::equal(a.image[i], b.image[i])) << "row " << i;
      EXPECT_TRUE(torch::equal(a.target[i], b.target[i])) << "row " << i;
      continue;
    }
    ASSERT_GT(on.sum().item<int64_t>(), 20) << "row " << i << ": the chest is in view";
    EXPECT_TRUE(torch::equal(after.index({~on}), before.index({~on}))) << "row " << i << ": the rest stays";
    const torch::Tensor p = before.index({on}), q = after.index({on});  // [n, 2] normalised (0.5 m)
    // rigid: every object point keeps its distance to the target's position, and to the first point
    const torch::Tensor t = b.target[i].narrow(0, 0, 2), u = a.target[i].narrow(0, 0, 2);
    EXPECT_LT(((q - u).norm(2, 1) - (p - t).norm(2, 1)).abs().max().item<double>(), 1e-4) << "row " << i;
    EXPECT_LT(((q - q[0]).norm(2, 1) - (p - p[0]).norm(2, 1)).abs().max().item<double>(), 1e-4)
        << "row " << i;
    // the centroid moves by the shift alone (<= 5 cm a side: 0.1 normalised units)
    const torch::Tensor moved = q.mean(0) - p.mean(0);
    EXPECT_LE(moved.abs().max().item<double>(), 0.1 + 1e-4) << "row " << i;
    // the turn: the angle of the farthest point seen from the first, within +-30 deg, and the target's
    // rotation turned by it
    const int64_t far = (p - p[0]).norm(2, 1).argmax().item<int64_t>();
    const torch::Tensor d0 = p[far] - p[0], d1 = q[far] - q[0];
    const double angle =
        std::atan2(d0[0].item<double>() * d1[1].item<double>() - d0[1].item<double>() * d1[0].item<double>(),
                   (d0 * d1).sum().item<double>());
    EXPECT_LE(std::abs(angle), sim::deg_to_rad(30) + 1e-3) << "row " << i;
    for (int col : {3, 6}) {
      const double x = b.target[i][col].item<double>(), y = b.target[i][col + 1].item<double>();
      EXPECT_NEAR(a.target[i][col].item<double>(), std::cos(angle) * x - std::sin(angle) * y, 1e-3)
          << "row " << i;
      EXPECT_NEAR(a.target[i][col + 1].item<double>(), std::sin(angle) * x + std::cos(angle) * y, 1e-3)
          << "row " << i;
    }
    EXPECT_EQ(a.target[i][2].item<double>(), b.target[i][2].item<double>()) << "row " << i << ": height";
    turned += std::abs(angle) > sim::deg_to_rad(1) ? 1 : 0;
  }
  EXPECT_GE(turned, 7) << "the turns are drawn, not zero";
  // the same generator state gives the same batch
  at::Generator again = at::detail::createCPUGenerator(11);
  nn::Batch a2 = b.index(torch::arange(B));
  augment_batch(a2, c, again);
  EXPECT_TRUE(torch::equal(a2.image, a.image));
  EXPECT_TRUE(torch::equal(a2.target, a.target));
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

// bench policy --profile: the training step's operations by self time, largest first; their self
// times add up to the profiled step (each range's time is counted once, in the range it is spent in)
TEST(BenchPolicyTest, TheProfileSplitsTheTrainingStepByOperation) {
  for (const std::string method : {"tudp", "ddpm"}) {
    PolicyConfig c = small_config(method, 1);
    c.train.batch = 4;
    const PolicyTimings plain = time_policy(c, {1}, 2);
    EXPECT_GT(plain.train_step_ms, 0) << method;
    EXPECT_TRUE(plain.profile.empty()) << method << ": no profile unless asked";
    const PolicyTimings t = time_policy(c, {1}, 2, true);
    ASSERT_FALSE(t.profile.empty()) << method;
    double sum = 0;
    std::map<std::string, double> calls;
    for (size_t i = 0; i < t.profile.size(); ++i) {
      EXPECT_GE(t.profile[i].ms_per_step, 0) << method << " " << t.profile[i].name;
      if (i > 0) {
        EXPECT_LE(t.profile[i].ms_per_step, t.profile[i - 1].ms_per_step) << method;
      }
      sum += t.profile[i].ms_per_step;
      calls[t.profile[i].name] = t.profile[i].calls_per_step;
    }
    EXPECT_NEAR(sum, t.profiled_step_ms, 1e-6 * std::max(1.0, t.profiled_step_ms)) << method;
    // the CNN runs forwards and backwards in every step, once per step
    EXPECT_GE(calls["aten::convolution_backward"], 1.0) << method;
    EXPECT_GE(calls["aten::mm"] + calls["aten::addmm"] + calls["aten::bmm"], 1.0) << method;
  }
  // a config that turns the task's objects is timed without the turn (synthetic observations have
  // no object masks), and says so, where it used to stop on the missing masks
  PolicyConfig turned = small_config("tudp", 1);
  turned.train.batch = 4;
  turned.train.object_yaw_deg = 20;
  EXPECT_TRUE(time_policy(turned, {1}, 1).objects_untimed);
  EXPECT_FALSE(time_policy(small_config("tudp", 1), {1}, 1).objects_untimed);
}

}  // namespace
}  // namespace tudp::policy
