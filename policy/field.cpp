#include "policy/field.h"

#include <torch/torch.h>

#include "policy/algorithms.h"
#include "policy/data.h"
#include "policy/predict.h"
#include "policy/torch_runtime.h"
#include "policy/trainer.h"
#include "sim/error.h"

namespace tudp::policy {
namespace {

// the points of `t` [1, M, k] as doubles
std::vector<double> values(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kDouble).cpu().contiguous().view({-1});
  return {c.data_ptr<double>(), c.data_ptr<double>() + c.numel()};
}

void append(std::vector<double>& to, const std::vector<double>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

// one panel's |v| and in-plane -v from a field v [1, m, 9], appended chunk by chunk
void add_field(FieldPanel& p, const torch::Tensor& v) {
  append(p.magnitude, values(v.norm(2, -1)));
  append(p.move_x, values(-v.select(2, 0)));
  append(p.move_y, values(-v.select(2, 1)));
}

constexpr int64_t kChunk = 256;  // grid points per forward pass

// The field's grid in normalised units: its n x n points over the plane of f, row-major from the
// lowest y, every other dimension the label's [1, 1, 9]
torch::Tensor plane_grid(const VelocityField& f, const torch::Tensor& label_t, const sim::Vec3& lo,
                         const sim::Vec3& hi) {
  const int n = f.resolution;
  const int64_t points = static_cast<int64_t>(n) * n;
  torch::Tensor grid = label_t.repeat({1, points, 1}).cpu().contiguous();
  {
    auto g = grid.accessor<float, 3>();
    for (int r = 0; r < n; ++r)
      for (int k = 0; k < n; ++k) {
        const double x = f.x_lo + (f.x_hi - f.x_lo) * k / (n - 1);
        const double y = f.y_lo + (f.y_hi - f.y_lo) * r / (n - 1);
        g[0][r * n + k][0] = static_cast<float>(2 * (x - lo.x()) / (hi.x() - lo.x()) - 1);
        g[0][r * n + k][1] = static_cast<float>(2 * (y - lo.y()) / (hi.y() - lo.y()) - 1);
      }
  }
  return grid;
}

// TUDP's panels: the ideal field towards the label, the learned one, and the score branch's reading
std::vector<FieldPanel> tudp_panels(Trainer& trainer, const PolicyConfig& c, const nn::Batch& b,
                                    const torch::Tensor& grid, const torch::Tensor& label_t) {
  const int64_t points = grid.size(1);
  nn::TudpNet& net = trainer.tudp_net;
  net->eval();
  const nn::Encoded e = net->encoder(b);
  FieldPanel ideal{"TUDP: ideal eps(y | label)", "|eps|", -1, {}, {}, {}};
  FieldPanel learned{"TUDP: learned eps(x, y)", "|eps|", -1, {}, {}, {}};
  FieldPanel score{"TUDP: score s(x, y)", "score s", -1, {}, {}, {}};
  for (int64_t first = 0; first < points; first += kChunk) {
    const torch::Tensor y = grid.narrow(1, first, std::min(kChunk, points - first));
    add_field(ideal, alg::conditional_field(y, label_t, c.tudp));
    add_field(learned, alg::field_from_output(y, net->field(e, y).first, c.tudp));
    append(score.magnitude, values(torch::sigmoid(net->score_logits(e, y))));
  }
  score.move_x.assign(score.magnitude.size(), 0.0);
  score.move_y.assign(score.magnitude.size(), 0.0);
  std::vector<FieldPanel> panels{std::move(ideal), std::move(learned)};
  // without phase 1 the score branch is never trained: no panel for it
  if (c.tudp.action_wise) panels.push_back(std::move(score));
  return panels;
}

// the baseline's panels: its noise at the first and the last timestep
std::vector<FieldPanel> ddpm_panels(Trainer& trainer, const PolicyConfig& c, const nn::Batch& b,
                                    const torch::Tensor& grid) {
  const int64_t points = grid.size(1);
  const auto long_opts = torch::TensorOptions().dtype(torch::kLong).device(grid.device());
  std::vector<FieldPanel> panels;
  nn::DdpmNet& net = trainer.ddpm_net;
  net->eval();
  const nn::Encoded e = net->encoder(b);
  for (const int t : {c.ddpm.train_timesteps - 1, 0}) {
    FieldPanel p{"baseline: eps(x, y, t = " + std::to_string(t) + ")", "|eps|", t, {}, {}, {}};
    const torch::Tensor ab = trainer.table[t].to(grid.device());
    for (int64_t first = 0; first < points; first += kChunk) {
      const int64_t m = std::min(kChunk, points - first);
      const torch::Tensor y = grid.narrow(1, first, m);
      torch::Tensor out = net->forward(e, y, torch::full({1, m}, t, long_opts)).first;
      // the noise that takes the predicted x0 to y (as the sampler reads it)
      if (c.ddpm.prediction == "sample") out = (y - torch::sqrt(ab) * out) / torch::sqrt(1.0 - ab);
      add_field(p, out);
    }
    panels.push_back(std::move(p));
  }
  return panels;
}

}  // namespace

VelocityField velocity_field(const std::filesystem::path& checkpoint, const Sample& sample, int index,
                             const FieldOptions& o) {
  if (o.resolution < 3 || o.resolution > 401) {
    throw InputError("field: resolution " + std::to_string(o.resolution) +
                     ", expected 3 to 401 points per axis");
  }
  if (!(o.half_width >= 0)) throw InputError("field: half width must be >= 0 m (0: the whole workspace)");
  const nlohmann::json meta = read_checkpoint_meta(checkpoint);
  const std::string where = "checkpoint '" + checkpoint.string() + "'";
  const PolicyConfig c = config_from_json(checkpoint_config(meta), where);
  const Vocabulary vocabulary = Vocabulary::from_words(meta.at("vocabulary").get<std::vector<std::string>>());
  check_observation(sample.observation, c.model.cameras, c.model.image_size);
  prepare_cpu_runtime(c.train.threads);
  const torch::Device device = choose_device(c.train.device);
  Trainer trainer(c, vocabulary.size(), device);
  trainer.load_for_inference(checkpoint);
  torch::NoGradGuard no_grad;

  VelocityField f;
  f.method = c.train.method;
  f.checkpoint = checkpoint.string();
  f.task = sample.observation.task;
  f.instruction = sample.observation.instruction;
  f.sample = index;
  f.episode = sample.episode;
  f.variation = sample.observation.variation;
  f.resolution = o.resolution;
  const sim::Vec3 label = sample.target.position;
  const sim::Vec3 &lo = c.model.workspace_lo, &hi = c.model.workspace_hi;
  f.label_x = label.x();
  f.label_y = label.y();
  f.z = label.z();
  if (o.half_width > 0) {
    f.x_lo = label.x() - o.half_width;
    f.x_hi = label.x() + o.half_width;
    f.y_lo = label.y() - o.half_width;
    f.y_hi = label.y() + o.half_width;
  } else {
    f.x_lo = lo.x();
    f.x_hi = hi.x();
    f.y_lo = lo.y();
    f.y_hi = hi.y();
  }
  // the grid in normalised units, row-major from the lowest y; every other dimension the label's
  const std::array<float, 9> y_hat = normalize_pose(sample.target.pose(), c.model);
  const torch::Tensor label_t =
      torch::from_blob(const_cast<float*>(y_hat.data()), {1, 1, nn::kActionDim}, torch::kFloat)
          .clone()
          .to(device);
  const torch::Tensor grid = plane_grid(f, label_t, lo, hi).to(device);
  const nn::Batch cpu_batch = make_batch({&sample.observation}, {}, vocabulary, c.model);
  const nn::Batch b = cpu_batch.to(device);
  if (f.method == Method::kTudp) {
    f.panels = tudp_panels(trainer, c, b, grid, label_t);
  } else {
    f.panels = ddpm_panels(trainer, c, b, grid);
  }
  // where the checkpoint's own denoising takes this observation (its N or K, one noise draw)
  LoadOptions load;
  const PolicyOutput predicted = predict_rows(trainer, c, cpu_batch, load, o.seed, 1).at(0);
  f.predicted_x = predicted.action.position.x();
  f.predicted_y = predicted.action.position.y();
  f.predicted_z = predicted.action.position.z();
  f.iterations = predicted.iterations;
  return f;
}

nlohmann::json to_json(const VelocityField& f) {
  nlohmann::json panels = nlohmann::json::array();
  for (const FieldPanel& p : f.panels) {
    panels.push_back({{"title", p.title},
                      {"value", p.value},
                      {"timestep", p.timestep},
                      {"magnitude", p.magnitude},
                      {"move_x", p.move_x},
                      {"move_y", p.move_y}});
  }
  return {{"method", to_string(f.method)},
          {"checkpoint", f.checkpoint},
          {"task", f.task},
          {"instruction", f.instruction},
          {"sample", f.sample},
          {"episode", f.episode},
          {"variation", f.variation},
          {"resolution", f.resolution},
          {"x_range_m", {f.x_lo, f.x_hi}},
          {"y_range_m", {f.y_lo, f.y_hi}},
          {"z_m", f.z},
          {"label_m", {f.label_x, f.label_y, f.z}},
          {"predicted_m", {f.predicted_x, f.predicted_y, f.predicted_z}},
          {"iterations", f.iterations},
          {"panels", panels}};
}

}  // namespace tudp::policy
