#include "policy/trainer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "policy/algorithms.h"
#include "sim/angles.h"
#include "sim/error.h"

namespace tudp::policy {
namespace fs = std::filesystem;
using nlohmann::json;

torch::Device choose_device(const std::string& setting) {
  if (setting == "cpu") return torch::kCPU;
  if (setting == "cuda") {
    if (!torch::cuda::is_available())
      throw InputError("train.device is cuda but this LibTorch sees no CUDA device");
    return torch::kCUDA;
  }
  return torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
}

Trainer::Trainer(const PolicyConfig& config, int vocabulary_size, torch::Device device)
    : c_(config), device_(device) {
  torch::manual_seed(config.train.seed);
  std::vector<torch::Tensor> params;
  if (config.train.method == Method::kTudp) {
    tudp_net = nn::TudpNet(config.model, vocabulary_size);
    tudp_net->to(device);
    params = tudp_net->parameters();
    phase1_ = config.tudp.action_wise
                  ? static_cast<int>(std::lround(config.tudp.phase1_fraction * config.train.steps))
                  : 0;
  } else {
    ddpm_net = nn::DdpmNet(config.model, vocabulary_size);
    ddpm_net->to(device);
    params = ddpm_net->parameters();
    table = alg::alpha_bar_table(config.ddpm.train_timesteps, nn::kActionDim, 3).to(device);
  }
  opt_ = std::make_unique<torch::optim::AdamW>(
      params, torch::optim::AdamWOptions(config.train.lr).weight_decay(config.train.weight_decay));
  params_ = params;
  if (config.train.ema > 0) {
    torch::NoGradGuard g;
    for (const auto& p : params_) average_.push_back(p.detach().clone());
  }
}

namespace {
// the key of the average's i-th tensor in a checkpoint
std::string average_key(size_t i) {
  char key[32];
  std::snprintf(key, sizeof key, "p%zu", i);
  return key;
}
}  // namespace

void Trainer::swap_average() {
  torch::NoGradGuard g;
  for (size_t i = 0; i < average_.size(); ++i) {
    const torch::Tensor w = params_[i].detach().clone();
    params_[i].detach().copy_(average_[i]);
    average_[i].copy_(w);
  }
}

double Trainer::lr_at(int step) const {
  const TrainConfig& t = c_.train;
  int start = 0, length = t.steps;
  if (t.per_phase && phase1_ > 0) {
    if (step < phase1_) {
      length = phase1_;
    } else {
      start = phase1_;
      length = t.steps - phase1_;
    }
  }
  const int k = step - start;
  if (k < t.warmup_steps) return t.lr * (k + 1.0) / t.warmup_steps;
  if (t.schedule == "constant") return t.lr;
  const double progress = static_cast<double>(k - t.warmup_steps) / std::max(1, length - t.warmup_steps);
  return t.lr * (t.lr_floor + (1.0 - t.lr_floor) * 0.5 * (1.0 + std::cos(sim::kPi * progress)));
}

namespace {
// TrainConfig::object_yaw_deg and object_shift_m: on the rows at an episode's start, the objects'
// points, the target and its focus turned about the vertical through the objects' centroid and shifted
void augment_objects(nn::Batch& b, const PolicyConfig& c, at::Generator& gen) {
  const TrainConfig& t = c.train;
  if (!t.turns_objects()) return;
  if (!b.object.defined() || !b.at_start.defined())
    throw InputError("train.object_yaw_deg and object_shift_m need the samples' object masks");
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  const int64_t B = b.image.size(0);
  // drawn for every row, so that a row's draw does not depend on which rows are at a start
  const torch::Tensor yaw = (torch::rand({B}, gen, opts) * 2 - 1) * sim::deg_to_rad(t.object_yaw_deg);
  const torch::Tensor shift = (torch::rand({B, 2}, gen, opts) * 2 - 1) * t.object_shift_m;
  const sim::Vec3 lo = c.model.workspace_lo, hi = c.model.workspace_hi;
  const sim::Vec3 centre = (lo + hi) / 2, half = (hi - lo) / 2;
  // the points in metres, [B, C, S, S] per axis
  const torch::Tensor pts = b.image.narrow(2, 3, 3);
  const torch::Tensor X = pts.select(2, 0) * half.x() + centre.x();
  const torch::Tensor Y = pts.select(2, 1) * half.y() + centre.y();
  const torch::Tensor on = b.object & b.at_start.view({B, 1, 1, 1});
  const torch::Tensor w = on.to(torch::kFloat32);
  const torch::Tensor count = w.sum({1, 2, 3});                          // [B]
  const torch::Tensor moved = count > 0;                                 // rows that change
  const torch::Tensor px = (X * w).sum({1, 2, 3}) / count.clamp_min(1);  // [B] the pivot
  const torch::Tensor py = (Y * w).sum({1, 2, 3}) / count.clamp_min(1);
  // every row is turned here; only the object pixels of the rows at a start, and those rows' target
  // and focus, take the result (the `where`s below)
  const torch::Tensor cs = torch::cos(yaw), sn = torch::sin(yaw);
  const torch::Tensor dx = shift.select(1, 0), dy = shift.select(1, 1);
  // x, y (m) of any shape [B, ...] turned about the row's pivot and shifted
  auto turn = [&](const torch::Tensor& x, const torch::Tensor& y) {
    std::vector<int64_t> shape(static_cast<size_t>(x.dim()), 1);
    shape[0] = B;
    const torch::Tensor c1 = cs.view(shape), s1 = sn.view(shape);
    const torch::Tensor ux = x - px.view(shape), uy = y - py.view(shape);
    return std::make_pair(c1 * ux - s1 * uy + px.view(shape) + dx.view(shape),
                          s1 * ux + c1 * uy + py.view(shape) + dy.view(shape));
  };
  {
    auto [xr, yr] = turn(X, Y);
    torch::Tensor image = b.image.clone();
    image.select(2, 3).copy_(torch::where(on, (xr - centre.x()) / half.x(), pts.select(2, 0)));
    image.select(2, 4).copy_(torch::where(on, (yr - centre.y()) / half.y(), pts.select(2, 1)));
    b.image = image;
  }
  auto turn_position = [&](const torch::Tensor& p) {  // [B, >= 3] normalised
    torch::Tensor out = p.clone();
    auto [xr, yr] = turn(p.select(1, 0) * half.x() + centre.x(), p.select(1, 1) * half.y() + centre.y());
    out.select(1, 0).copy_((xr - centre.x()) / half.x());
    out.select(1, 1).copy_((yr - centre.y()) / half.y());
    return out;
  };
  torch::Tensor target = turn_position(b.target);
  for (int col : {3, 6}) {  // the rotation's two columns
    const torch::Tensor x = b.target.select(1, col), y = b.target.select(1, col + 1);
    target.select(1, col).copy_(cs * x - sn * y);
    target.select(1, col + 1).copy_(sn * x + cs * y);
  }
  // rows that stay keep their values exactly (the turn by 0 about the pivot rounds)
  const torch::Tensor rows = moved.view({B, 1});
  b.target = torch::where(rows, target, b.target);
  if (b.focus.defined()) b.focus = torch::where(rows, turn_position(b.focus), b.focus);
}
}  // namespace

void augment_batch(nn::Batch& b, const PolicyConfig& c, at::Generator& gen) {
  const TrainConfig& t = c.train;
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  augment_objects(b, c, gen);
  if (t.history_noise_m > 0) {
    // every past pose's position by its own offset, in normalised units per axis
    const sim::Vec3 half = (c.model.workspace_hi - c.model.workspace_lo) / 2;
    const torch::Tensor scale = torch::tensor(
        {t.history_noise_m / half.x(), t.history_noise_m / half.y(), t.history_noise_m / half.z()}, opts);
    const torch::Tensor u = torch::rand({b.history.size(0), b.history.size(1), 3}, gen, opts) * 2 - 1;
    b.history = b.history.clone();
    b.history.narrow(-1, 0, 3).add_(u * scale);
  }
  if (t.shift_m <= 0 && t.yaw_deg <= 0) return;
  const int64_t B = b.image.size(0);
  const torch::Tensor shift = (torch::rand({B, 2}, gen, opts) * 2 - 1) * t.shift_m;
  const torch::Tensor yaw = (torch::rand({B}, gen, opts) * 2 - 1) * sim::deg_to_rad(t.yaw_deg);
  const sim::Vec3 lo = c.model.workspace_lo, hi = c.model.workspace_hi;
  const sim::Vec3 centre = (lo + hi) / 2, half = (hi - lo) / 2;
  // the robot's base: turning about it keeps the scene one the arm could see from another joint 1
  const double px = -0.3, py = 0.0;
  const torch::Tensor cs = torch::cos(yaw), sn = torch::sin(yaw);
  // positions [B, ..., 3] (normalised) and directions [B, ..., 3]; `dims` leading dims after B
  auto turn_points = [&](torch::Tensor p) {  // p [B, K, 3] normalised, returns the same
    const torch::Tensor x = p.select(-1, 0) * half.x() + centre.x() - px;
    const torch::Tensor y = p.select(-1, 1) * half.y() + centre.y() - py;
    const torch::Tensor c1 = cs.view({B, 1}), s1 = sn.view({B, 1});
    const torch::Tensor xr = c1 * x - s1 * y + px + shift.select(1, 0).view({B, 1});
    const torch::Tensor yr = s1 * x + c1 * y + py + shift.select(1, 1).view({B, 1});
    return torch::stack({(xr - centre.x()) / half.x(), (yr - centre.y()) / half.y(), p.select(-1, 2)}, -1);
  };
  auto turn_dirs = [&](const torch::Tensor& d) {  // d [B, K, 3]
    const torch::Tensor c1 = cs.view({B, 1}), s1 = sn.view({B, 1});
    const torch::Tensor x = d.select(-1, 0), y = d.select(-1, 1);
    return torch::stack({c1 * x - s1 * y, s1 * x + c1 * y, d.select(-1, 2)}, -1);
  };
  auto turn_pose = [&](const torch::Tensor& y9) {  // [B, K, >= 9]
    torch::Tensor out = y9.clone();
    out.narrow(-1, 0, 3).copy_(turn_points(y9.narrow(-1, 0, 3)));
    out.narrow(-1, 3, 3).copy_(turn_dirs(y9.narrow(-1, 3, 3)));
    out.narrow(-1, 6, 3).copy_(turn_dirs(y9.narrow(-1, 6, 3)));
    return out;
  };
  // the images' points: [B, C, 6, S, S], channels 3..5
  const int64_t C = b.image.size(1), S = b.image.size(3);
  torch::Tensor xyz = b.image.narrow(2, 3, 3).permute({0, 1, 3, 4, 2}).reshape({B, C * S * S, 3});
  xyz = turn_points(xyz).view({B, C, S, S, 3}).permute({0, 1, 4, 2, 3});
  b.image = torch::cat({b.image.narrow(2, 0, 3), xyz}, 2);
  b.history = turn_pose(b.history);
  b.target = turn_pose(b.target.unsqueeze(1)).squeeze(1);
  if (b.focus.defined()) b.focus = turn_points(b.focus.unsqueeze(1)).squeeze(1);
}

namespace {
// the gripper's two BCE terms (open, ignore collisions) of every noisy action of a row
torch::Tensor gripper_loss(const torch::Tensor& grip, const nn::Batch& b) {
  const torch::Tensor open = b.open.unsqueeze(1).expand_as(grip.select(2, 0));
  const torch::Tensor collide = b.collide.unsqueeze(1).expand_as(grip.select(2, 1));
  return torch::binary_cross_entropy_with_logits(grip.select(2, 0), open) +
         torch::binary_cross_entropy_with_logits(grip.select(2, 1), collide);
}
}  // namespace

torch::Tensor Trainer::anchor_term(const torch::Tensor& logits, const nn::Encoded& e,
                                   const nn::Batch& b) const {
  if (!logits.defined() || c_.model.anchor_loss <= 0) return {};
  // ModelConfig::anchor_target: every row towards its label's position, or the rows with a focus
  // towards it
  const torch::Tensor ce = c_.model.anchor_target == "interaction"
                               ? nn::anchor_loss(logits, e, b.focus, c_.model.anchor_tau, b.has_focus)
                               : nn::anchor_loss(logits, e, b.target.narrow(1, 0, 3), c_.model.anchor_tau);
  return c_.model.anchor_loss * ce;
}

torch::Tensor Trainer::tudp_loss(const nn::Batch& b, int step, at::Generator& gen, StepLosses& out) {
  tudp_net->train();
  const TudpConfig& t = c_.tudp;
  const int M = t.noisy_per_observation;
  const bool phase1 = step < phase1_;
  out.phase = phase1 ? 1 : 2;
  nn::Encoded e;
  if (!phase1 && !t.finetune_encoder && t.action_wise) {
    torch::NoGradGuard g;
    e = tudp_net->encoder(b);
  } else {
    e = tudp_net->encoder(b);
  }
  if (phase1) {
    const torch::Tensor y = alg::noisy_actions(b.target.cpu(), M, t, gen).to(device_);
    const torch::Tensor y_hat = b.target.unsqueeze(1).expand_as(y);
    const torch::Tensor loss =
        alg::score_loss(tudp_net->score_logits(e, y), alg::score_label(y, y_hat, t), t).mean();
    out.score = loss.item<double>();
    return loss;
  }
  torch::Tensor y = alg::field_actions(b.target.cpu(), M, t, gen);
  y = y.to(device_);
  const torch::Tensor y_hat = b.target.unsqueeze(1).expand_as(y);
  torch::Tensor lambda = torch::ones(y.sizes().slice(0, 2), y.options());
  if (t.action_wise) {
    torch::NoGradGuard g;
    lambda = alg::action_weight(torch::sigmoid(tudp_net->score_logits(e, y)), y, y_hat, t);
  }
  torch::Tensor logits;
  const auto [raw, grip] = tudp_net->field(e, y, &logits);
  const torch::Tensor eps = alg::field_from_output(y, raw, t);
  torch::Tensor noise =
      alg::noise_loss(eps, lambda.unsqueeze(-1) * alg::conditional_field(y, y_hat, t), t).mean();
  if (const torch::Tensor a = anchor_term(logits, e, b); a.defined()) noise = noise + a;
  if (t.target_loss > 0) {
    // the field's point itself against the label, the position weighted 3 : 1
    noise = noise + t.target_loss * alg::position_weighted(raw - y_hat, 3.0).abs().sum(-1).mean();
  }
  const torch::Tensor g = gripper_loss(grip, b);
  out.noise = noise.item<double>();
  out.gripper = g.item<double>();
  torch::Tensor loss = noise + t.w_open * g;
  if (t.action_wise && t.score_in_phase2) {
    // the score branch goes on learning, on phase 1's sampling, from the encoder as it is now
    const torch::Tensor ys = alg::noisy_actions(b.target.cpu(), M, t, gen).to(device_);
    const torch::Tensor score =
        alg::score_loss(tudp_net->score_logits(e, ys),
                        alg::score_label(ys, b.target.unsqueeze(1).expand_as(ys), t), t)
            .mean();
    out.score = score.item<double>();
    loss = loss + score;
  }
  return loss;
}

torch::Tensor Trainer::ddpm_loss(const nn::Batch& b, at::Generator& gen, StepLosses& out) {
  ddpm_net->train();
  const DdpmConfig& d = c_.ddpm;
  const int M = d.noisy_per_observation;
  const int64_t B = b.target.size(0);
  out.phase = 0;
  const nn::Encoded e = ddpm_net->encoder(b);
  const torch::Tensor ts = torch::randint(0, d.train_timesteps, {B, M}, gen, torch::kLong).to(device_);
  const torch::Tensor n = torch::randn({B, M, nn::kActionDim}, gen).to(device_);
  const torch::Tensor x0 = b.target.unsqueeze(1).expand({B, M, nn::kActionDim});
  const torch::Tensor xt = alg::q_sample(x0, ts, n, table);
  torch::Tensor logits;
  const auto [pred, grip] = ddpm_net->forward(e, xt, ts, &logits);
  // the L1 loss on what the network predicts: the noise, or the sample x0
  const torch::Tensor truth = d.prediction == "sample" ? x0 : n;
  const torch::Tensor pos = (pred.narrow(2, 0, 3) - truth.narrow(2, 0, 3)).abs().mean();
  const torch::Tensor rot = (pred.narrow(2, 3, 6) - truth.narrow(2, 3, 6)).abs().mean();
  torch::Tensor noise = d.position_weight * pos + d.rotation_weight * rot;
  if (const torch::Tensor a = anchor_term(logits, e, b); a.defined()) noise = noise + a;
  const torch::Tensor g = gripper_loss(grip, b);
  out.noise = noise.item<double>();
  out.gripper = g.item<double>();
  return noise + d.w_open * g;
}

StepLosses Trainer::step(const nn::Batch& data, const torch::Tensor& rows, int step) {
  const double lr = lr_at(step);
  for (auto& group : opt_->param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
  at::Generator gen = at::detail::createCPUGenerator(
      seed_hash(Seed{c_.train.seed}, "noise", {static_cast<std::uint64_t>(step)}).value);
  nn::Batch b = data.index(rows);
  if (c_.train.paraphrases && b.paraphrase_words.defined()) {
    // one of each sample's paraphrases
    const torch::Tensor u = torch::rand({b.words.size(0)}, gen);
    const torch::Tensor pick = torch::clamp_max((u * b.paraphrase_count.to(torch::kFloat32)).to(torch::kLong),
                                                b.paraphrase_count - 1);
    b.words = b.paraphrase_words.index({torch::arange(b.words.size(0)), pick});
  }
  {
    at::Generator aug = at::detail::createCPUGenerator(
        seed_hash(Seed{c_.train.seed}, "augment", {static_cast<std::uint64_t>(step)}).value);
    augment_batch(b, c_, aug);
  }
  b = b.to(device_);
  StepLosses out;
  const torch::Tensor loss = tudp_net ? tudp_loss(b, step, gen, out) : ddpm_loss(b, gen, out);
  // gradients are dropped, not zeroed: a frozen branch (the score branch in phase 2) must not move by
  // the optimiser's momentum or weight decay, and a resumed run must see the same as an unbroken one
  for (auto& group : opt_->param_groups()) {
    for (auto& p : group.params()) p.mutable_grad() = torch::Tensor();
  }
  loss.backward();
  opt_->step();
  if (!average_.empty()) {
    torch::NoGradGuard g;
    const double d = std::min(c_.train.ema, (1.0 + step) / (10.0 + step));
    for (size_t i = 0; i < average_.size(); ++i) average_[i].mul_(d).add_(params_[i].detach(), 1.0 - d);
  }
  out.total = loss.item<double>();
  return out;
}

namespace {
// AdamW's state in a checkpoint, by the index of each parameter: LibTorch's Optimizer::save keys it by
// the parameters' memory addresses, so two runs of the same training wrote checkpoints of different
// bytes (the same weights). The learning rate is set at every step and the rest comes from the config
constexpr const char* kOptimizerByIndex = "adamw_by_index";
std::string optimizer_key(size_t i, const char* what) {
  char key[48];
  std::snprintf(key, sizeof key, "p%zu_%s", i, what);
  return key;
}
}  // namespace

void Trainer::save_optimizer(torch::serialize::OutputArchive& out) const {
  out.write(kOptimizerByIndex, torch::tensor(static_cast<int64_t>(params_.size())));
  for (size_t i = 0; i < params_.size(); ++i) {
    const auto it = opt_->state().find(c10::guts::to_string(params_[i].unsafeGetTensorImpl()));
    if (it == opt_->state().end()) continue;  // no step has reached it yet
    const auto& s = static_cast<const torch::optim::AdamWParamState&>(*it->second);
    out.write(optimizer_key(i, "step"), torch::tensor(s.step()));
    out.write(optimizer_key(i, "exp_avg"), s.exp_avg());
    out.write(optimizer_key(i, "exp_avg_sq"), s.exp_avg_sq());
    if (s.max_exp_avg_sq().defined()) out.write(optimizer_key(i, "max_exp_avg_sq"), s.max_exp_avg_sq());
  }
}

void Trainer::load_optimizer(torch::serialize::InputArchive& in) {
  torch::Tensor count;
  if (!in.try_read(kOptimizerByIndex, count)) {
    opt_->load(in);  // a checkpoint written before: LibTorch's own layout
    return;
  }
  if (count.item<int64_t>() != static_cast<int64_t>(params_.size())) {
    throw InputError("the checkpoint's optimizer holds " + std::to_string(count.item<int64_t>()) +
                     " parameters, this model has " + std::to_string(params_.size()));
  }
  opt_->state().clear();
  for (size_t i = 0; i < params_.size(); ++i) {
    torch::Tensor step, avg, avg_sq, max_sq;
    if (!in.try_read(optimizer_key(i, "step"), step)) continue;
    in.read(optimizer_key(i, "exp_avg"), avg);
    in.read(optimizer_key(i, "exp_avg_sq"), avg_sq);
    auto s = std::make_unique<torch::optim::AdamWParamState>();
    s->step(step.item<int64_t>());
    s->exp_avg(avg.to(device_));
    s->exp_avg_sq(avg_sq.to(device_));
    if (in.try_read(optimizer_key(i, "max_exp_avg_sq"), max_sq)) s->max_exp_avg_sq(max_sq.to(device_));
    opt_->state()[c10::guts::to_string(params_[i].unsafeGetTensorImpl())] = std::move(s);
  }
}

void Trainer::save(const fs::path& path, int step, const Vocabulary& vocabulary) const {
  torch::serialize::OutputArchive archive, model, average, optim;
  if (tudp_net) {
    tudp_net->save(model);
  } else {
    ddpm_net->save(model);
  }
  if (!average_.empty()) {
    // an archive keeps the tensors it is given, not their values, so the average goes in as its own
    // tensors, in the order of the network's parameters
    for (size_t i = 0; i < average_.size(); ++i) average.write(average_key(i), average_[i]);
    archive.write("average", average);
  }
  save_optimizer(optim);
  archive.write("model", model);
  archive.write("optimizer", optim);
  const json meta = {{"format", kCheckpointFormat},
                     {"method", to_string(c_.train.method)},
                     {"step", step},
                     {"config", to_json(c_)},
                     {"vocabulary", vocabulary.words()}};
  archive.write("meta", c10::IValue(meta.dump()));
  // written beside and renamed into place: a killed run never leaves a half checkpoint
  const fs::path tmp = path.string() + ".tmp";
  archive.save_to(tmp.string());
  fs::rename(tmp, path);
}

json read_checkpoint_meta(const fs::path& path) {
  if (!fs::exists(path)) throw InputError("checkpoint '" + path.string() + "' does not exist");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
  } catch (const c10::Error&) {
    throw InputError("checkpoint '" + path.string() + "' is truncated or not a LibTorch archive");
  }
  c10::IValue meta;
  if (!archive.try_read("meta", meta) || !meta.isString()) {
    throw InputError("'" + path.string() + "' is not a tudp-bench checkpoint (no meta record)");
  }
  return parse_checkpoint_meta(meta.toStringRef(), "checkpoint '" + path.string() + "'");
}

json parse_checkpoint_meta(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception&) {
    throw InputError(source + " has a corrupt meta record");
  }
  if (!j.is_object()) throw InputError(source + " has a meta record that is not a JSON object");
  const json format = j.value("format", json());
  if (format != kCheckpointFormat) {
    throw InputError(source + " is a checkpoint of format " + format.dump() + ", expected '" +
                     kCheckpointFormat + "'");
  }
  if (!j.contains("method") || !j["method"].is_string())
    throw InputError(source + " has a meta record without a method");
  if (!j.contains("config") || !j["config"].is_object())
    throw InputError(source + " has a meta record without a config object");
  return j;
}

void check_checkpoint_method(const json& meta, Method expected, const fs::path& path) {
  const std::string theirs = meta.value("method", "?");
  if (theirs != to_string(expected)) {
    throw InputError("checkpoint '" + path.string() + "' is of method '" + theirs + "', expected '" +
                     to_string(expected) + "'");
  }
}

json checkpoint_config(const json& meta) {
  json c = meta.at("config");
  auto default_to = [&](const char* section, const char* key, const json& value) {
    if (c.contains(section) && c[section].is_object() && !c[section].contains(key)) c[section][key] = value;
  };
  default_to("tudp", "field_output", "direct");
  default_to("model", "position_readout", "absolute");
  default_to("model", "equivariant", false);
  default_to("ddpm", "prediction", "epsilon");
  default_to("model", "geometry", "xyz");
  default_to("model", "rotary_wavelengths", json::array({2.0, 200.0}));
  default_to("model", "anchor_stride", 8);
  default_to("model", "history_anchors", true);
  default_to("model", "anchor_features", false);
  default_to("model", "anchor_window", 0.0);
  default_to("model", "anchor_votes", 0);
  default_to("model", "anchors_in_workspace", false);
  default_to("tudp", "position_weight", 1.0);
  default_to("tudp", "target_loss", 0.0);
  default_to("tudp", "clip_sample", false);
  default_to("tudp", "score_in_phase2", false);
  default_to("tudp", "step", "field");
  default_to("model", "anchor_target", "keyframe");
  default_to("model", "history_order", false);
  default_to("model", "clamp_position", false);
  default_to("model", "clamp_margin_m", 0.01);
  default_to("model", "position_lo", json::array());
  default_to("model", "position_hi", json::array());
  return c;
}

json Trainer::load_for_inference(const fs::path& path) {
  json meta = load(path);
  swap_average();
  return meta;
}

json Trainer::load(const fs::path& path) {
  const json meta = read_checkpoint_meta(path);
  check_checkpoint_method(meta, c_.train.method, path);
  // the same weights read through another output layer would be another policy
  const json recorded = checkpoint_config(meta);
  const json mine = to_json(c_);
  std::vector<std::string> keys = {"/model/position_readout"};
  keys.push_back(c_.train.method == Method::kTudp ? "/tudp/field_output" : "/ddpm/prediction");
  for (const std::string& key : keys) {
    const json::json_pointer ptr(key);
    const std::string theirs = recorded.value(ptr, std::string("?")), ours = mine.at(ptr).get<std::string>();
    if (theirs != ours) {
      std::string name = key.substr(1);
      std::replace(name.begin(), name.end(), '/', '.');
      throw InputError("checkpoint '" + path.string() + "' was trained with " + name + " '" + theirs +
                       "', expected '" + ours + "'");
    }
  }
  torch::serialize::InputArchive archive, model, average, optim;
  archive.load_from(path.string(), device_);
  archive.read("model", model);
  archive.read("optimizer", optim);
  try {
    if (tudp_net) {
      tudp_net->load(model);
    } else {
      ddpm_net->load(model);
    }
    if (!average_.empty()) {
      // a checkpoint of a run without the average has none: then it starts from the weights
      torch::NoGradGuard g;
      const bool kept = archive.try_read("average", average);
      for (size_t i = 0; i < average_.size(); ++i) {
        if (kept) {
          torch::Tensor t;
          average.read(average_key(i), t);
          average_[i].copy_(t);
        } else {
          average_[i].copy_(params_[i].detach());
        }
      }
    }
    load_optimizer(optim);
  } catch (const c10::Error& e) {
    throw InputError("checkpoint '" + path.string() +
                     "' does not fit this model's config: " + e.what_without_backtrace());
  }
  return meta;
}

}  // namespace tudp::policy
