// Checkpoints of policies trained on a small real dataset (train_fixture.h): what they keep, save/load,
// resume, the weights' average, bad input, the field figure, the score branch's phases and its choice
// among candidates.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "eval/field_plot.h"
#include "eval/observations.h"
#include "eval/policies.h"
#include "policy/data.h"
#include "policy/ensemble.h"
#include "policy/field.h"
#include "policy/policy.h"
#include "policy/predict.h"
#include "policy/probe.h"
#include "policy/train.h"
#include "policy/trainer.h"
#include "sim/error.h"
#include "tasks/generate.h"
#include "tests/policy/train_fixture.h"

namespace tudp::policy {
namespace {

namespace fs = std::filesystem;
using namespace train_fixture;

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
  EXPECT_EQ(c.tudp.step, TudpStep::kField) << "checkpoints from before tudp.step iterate as they did";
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
    // the same run twice writes the same checkpoint, byte for byte (the optimizer's state by
    // parameter index, not by the parameters' memory addresses)
    TrainOptions twice = whole;
    twice.out = scratch("twice_" + method);
    train_policy(data, vocab, small_config(method, 12), twice);
    const std::string written = file_bytes(a.checkpoint);
    EXPECT_GT(written.size(), 1000U);
    EXPECT_TRUE(file_bytes(twice.out / "last.ckpt") == written) << method << ": the same bytes";
    EXPECT_NE(x, pa->act(o, Seed{43}).action.to_array()) << method << ": another seed, another draw";
    // LoadOptions::anchor_window: the readout of the same weights averages fewer anchors, and a
    // window of 0 is the checkpoint's own readout (trained without one)
    LoadOptions windowed;
    windowed.anchor_window = 0.05;
    EXPECT_NE(load_policy(a.checkpoint, windowed)->act(o, Seed{42}).action.to_array(), x) << method;
    windowed.anchor_window = 0.0;
    EXPECT_EQ(load_policy(a.checkpoint, windowed)->act(o, Seed{42}).action.to_array(), x) << method;
    windowed.anchor_window = -1.0;
    EXPECT_THROW(load_policy(a.checkpoint, windowed), InputError) << method;
  }
}

// model.clamp_position: train writes the training keyframes' box into the checkpoint (or keeps the
// one the config gives), and a clamped policy's position is the unclamped one clamped into it
TEST(TrainTest, AClampedPositionLiesInTheTrainingKeyframesBox) {
  const auto data = samples();
  const auto vocab = eval::task_vocabulary();
  TrainOptions o;
  o.progress = false;
  o.out = scratch("clamp_box");
  const TrainReport plain = train_policy(data, vocab, small_config("tudp", 6), o);
  const PolicyConfig written =
      config_from_json(checkpoint_config(read_checkpoint_meta(plain.checkpoint)), "checkpoint");
  ASSERT_EQ(written.model.position_lo.size(), 3U);
  ASSERT_EQ(written.model.position_hi.size(), 3U);
  for (int i = 0; i < 3; ++i) {
    double lo = 1e9, hi = -1e9;
    for (const Sample& s : data) {
      lo = std::min(lo, s.target.position[i]);
      hi = std::max(hi, s.target.position[i]);
    }
    EXPECT_EQ(written.model.position_lo[static_cast<size_t>(i)], lo) << "axis " << i;
    EXPECT_EQ(written.model.position_hi[static_cast<size_t>(i)], hi) << "axis " << i;
  }
  EXPECT_FALSE(written.model.clamp_position) << "off by default";
  // a box given in the config is kept: a 2 cm cube, no margin
  PolicyConfig c = small_config("tudp", 6);
  c.model.clamp_position = true;
  c.model.clamp_margin_m = 0.0;
  c.model.position_lo = {0.30, -0.10, 0.90};
  c.model.position_hi = {0.32, -0.08, 0.92};
  o.out = scratch("clamp_given");
  const TrainReport boxed = train_policy(data, vocab, c, o);
  LoadOptions off;
  off.clamp_position = false;
  int outside = 0;
  for (size_t k = 0; k < data.size(); k += 3) {
    const Observation& obs = data[k].observation;
    const sim::Action a = load_policy(boxed.checkpoint)->act(obs, Seed{7}).action;
    const sim::Action free = load_policy(boxed.checkpoint, off)->act(obs, Seed{7}).action;
    for (int i = 0; i < 3; ++i) {
      const double lo = c.model.position_lo[static_cast<size_t>(i)],
                   hi = c.model.position_hi[static_cast<size_t>(i)];
      EXPECT_EQ(a.position[i], std::clamp(free.position[i], lo, hi)) << "sample " << k << " axis " << i;
      outside += (free.position[i] < lo || free.position[i] > hi) ? 1 : 0;
    }
    EXPECT_EQ(a.quat_xyzw, free.quat_xyzw) << "the rotation is not clamped";
  }
  EXPECT_GT(outside, 0) << "an unclamped position left the cube, so the clamp was exercised";
  PolicyConfig bad = small_config("tudp", 6);
  bad.model.position_lo = {0.0, 0.0};
  EXPECT_THROW(validate(bad, "a box of two numbers"), InputError);
  bad.model.position_lo = {0.0, 0.0, 1.0};
  bad.model.position_hi = {0.1, 0.1, 0.9};
  EXPECT_THROW(validate(bad, "a box upside down"), InputError);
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
  want_ddpm.method = Method::kDdpm;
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
  direct.tudp.step = TudpStep::kField;  // a direct output has no point to step to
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
  absolute.tudp.step = TudpStep::kField;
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
  EXPECT_EQ(f.method, Method::kTudp);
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

// an ensemble of checkpoints takes, each step, the action of the member at the medoid, each member
// with its own seed; a checkpoint of the other method is refused with both files named, and eval's
// registry makes the ensemble from a comma-separated --checkpoint
TEST(TrainTest, AnEnsembleOfCheckpointsActsAsItsMedoidMember) {
  const auto data = samples();
  std::vector<fs::path> ckpts;
  for (const auto& [method, seed] : std::vector<std::pair<std::string, std::uint64_t>>{
           {"tudp", 0}, {"tudp", 1}, {"tudp", 2}, {"ddpm", 0}}) {
    PolicyConfig c = small_config(method, 4);
    c.train.seed = seed;
    TrainOptions o;
    o.progress = false;
    o.out = scratch("ensemble_" + method + std::to_string(seed));
    ckpts.push_back(train_policy(data, eval::task_vocabulary(), c, o).checkpoint);
  }
  const std::vector<fs::path> tudp(ckpts.begin(), ckpts.begin() + 3);
  auto ensemble = load_ensemble(tudp);
  EXPECT_EQ(ensemble->name(), "tudp");
  for (const size_t k : {size_t{0}, size_t{7}}) {
    const Observation& obs = data[k].observation;
    const Seed seed{100 + k};
    std::vector<PolicyOutput> alone;
    std::vector<sim::Vec3> positions;
    for (size_t i = 0; i < tudp.size(); ++i) {
      alone.push_back(load_policy(tudp[i])->act(obs, seed_hash(seed, "ensemble member", {i})));
      positions.push_back(alone.back().action.position);
    }
    const PolicyOutput out = ensemble->act(obs, seed);
    const PolicyOutput& chosen = alone[static_cast<size_t>(medoid(positions))];
    EXPECT_EQ(out.action.position, chosen.action.position) << "sample " << k;
    EXPECT_EQ(out.action.quat_xyzw, chosen.action.quat_xyzw);
    EXPECT_EQ(out.iterations, chosen.iterations);
  }
  try {
    load_ensemble({ckpts[0], ckpts[1], ckpts[3]});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ensemble member 2 is a ddpm policy; member 0 is tudp"), std::string::npos) << m;
    EXPECT_NE(m.find(ckpts[3].string()), std::string::npos) << m;
  }
  eval::PolicySpec spec;
  spec.policy = tudp[0].string() + "," + tudp[1].string() + "," + tudp[2].string();
  auto from_eval = eval::make_policy(spec);
  EXPECT_EQ(from_eval->method(), "tudp");
  spec.method = Method::kDdpm;
  EXPECT_THROW(eval::make_policy(spec), InputError) << "--method applies to every member";

  // the choice by score: each member's score branch rates every member's action (ratings in
  // [0, 1], the same for the same inputs) and the highest summed rating acts
  auto by_score = load_ensemble(tudp, {}, EnsembleChoice::kScore);
  for (const size_t k : {size_t{0}, size_t{7}}) {
    const Observation& obs = data[k].observation;
    const Seed seed{100 + k};
    std::vector<std::unique_ptr<Policy>> alone;
    std::vector<sim::Action> actions;
    for (size_t i = 0; i < tudp.size(); ++i) {
      alone.push_back(load_policy(tudp[i]));
      ASSERT_TRUE(alone.back()->rates_actions());
      actions.push_back(alone.back()->act(obs, seed_hash(seed, "ensemble member", {i})).action);
    }
    std::vector<std::vector<double>> ratings;
    for (const auto& m : alone) {
      ratings.push_back(m->rate(obs, actions));
      ASSERT_EQ(ratings.back().size(), actions.size());
      for (double r : ratings.back()) {
        EXPECT_GE(r, 0.0);
        EXPECT_LE(r, 1.0);
      }
      EXPECT_EQ(m->rate(obs, actions), ratings.back()) << "the same inputs, the same ratings";
    }
    const PolicyOutput out = by_score->act(obs, seed);
    EXPECT_EQ(out.action.position, actions[static_cast<size_t>(best_rated(ratings))].position)
        << "sample " << k;
  }
  // the baseline has no score branch; one checkpoint is no ensemble to choose in
  try {
    load_ensemble({ckpts[3], ckpts[3], ckpts[3]}, {}, EnsembleChoice::kScore);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ensemble member 0 (a ddpm policy) cannot rate actions"),
              std::string::npos)
        << e.what();
  }
  spec.method.reset();
  spec.ensemble_choice = EnsembleChoice::kScore;
  EXPECT_EQ(eval::make_policy(spec)->method(), "tudp");
  spec.policy = tudp[0].string();
  try {
    eval::make_policy(spec);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the ensemble choice score needs an ensemble"), std::string::npos)
        << e.what();
  }
}

// LoadOptions::candidates: K starts per action, the end point the score branch rates highest kept;
// written out here as the loop it is (the field's point K times from K draws, then the scores'
// argmax) it gives the same bits. One candidate is the one draw of before; checkpoints without a
// trained score branch refuse more
TEST(TrainTest, CandidatesKeepTheEndPointTheScoreBranchRatesHighest) {
  const auto data = samples();
  PolicyConfig c = small_config("tudp", 4);
  ASSERT_EQ(c.tudp.step, TudpStep::kTarget);
  TrainOptions o;
  o.progress = false;
  o.out = scratch("candidates_tudp");
  const fs::path ckpt = train_policy(data, eval::task_vocabulary(), c, o).checkpoint;
  Trainer trainer(c, eval::task_vocabulary().size(), torch::kCPU);
  trainer.load_for_inference(ckpt);
  trainer.tudp_net->eval();
  {
    torch::NoGradGuard no_grad;
    const nn::Batch b = make_batch({&data[3].observation}, {}, eval::task_vocabulary(), c.model);
    const nn::Encoded e = trainer.tudp_net->encoder(b);
    const int K = 5, N = 4;
    at::Generator g1 = at::detail::createCPUGenerator(9);
    const Predicted chosen = predict_tudp(trainer.tudp_net, c.tudp, e, N, false, 0.0, g1, torch::kCPU, K);
    at::Generator g2 = at::detail::createCPUGenerator(9);
    torch::Tensor y = torch::randn({1, K, nn::kActionDim}, g2), grip;
    for (int t = 0; t < N; ++t) {
      torch::Tensor out;
      std::tie(out, grip) = trainer.tudp_net->field(e, y);
      y = y - (y - out);  // the step to the field's point, as predict_tudp writes it
    }
    const torch::Tensor scores = trainer.tudp_net->score_logits(e, y);  // [1, K]
    const int64_t best = scores.argmax(1).item<int64_t>();
    EXPECT_TRUE(torch::equal(chosen.y, y.select(1, best))) << "candidate " << best;
    EXPECT_TRUE(torch::equal(chosen.grip, grip.select(1, best)));
    EXPECT_EQ(chosen.iterations.item<int64_t>(), N);
    // the candidates differ, and the one kept is rated at least as high as every other
    EXPECT_GT((y.select(1, 0) - y.select(1, 1)).abs().max().item<double>(), 1e-4);
    EXPECT_EQ(scores.max().item<float>(), scores[0][best].item<float>());
  }
  // one candidate: the policy acts as without the option
  LoadOptions one;
  one.candidates = 1;
  const Seed seed{4};
  EXPECT_EQ(load_policy(ckpt, one)->act(data[3].observation, seed).action.position,
            load_policy(ckpt)->act(data[3].observation, seed).action.position);
  // refusals: out of range, and a checkpoint with no trained score branch (the baseline)
  LoadOptions none;
  none.candidates = 0;
  EXPECT_THROW(load_policy(ckpt, none), InputError);
  PolicyConfig d = small_config("ddpm", 4);
  o.out = scratch("candidates_ddpm");
  const fs::path ddpm = train_policy(data, eval::task_vocabulary(), d, o).checkpoint;
  LoadOptions two;
  two.candidates = 2;
  try {
    load_policy(ddpm, two);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("no trained score branch"), std::string::npos) << m;
    EXPECT_NE(m.find(ddpm.string()), std::string::npos) << m;
  }
  eval::PolicySpec spec;
  spec.policy = ddpm.string();
  spec.candidates = 2;
  EXPECT_THROW(eval::make_policy(spec), InputError) << "eval passes the option on";
}

}  // namespace
}  // namespace tudp::policy
