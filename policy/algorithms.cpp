#include "policy/algorithms.h"

#include <cmath>

#include "sim/angles.h"

namespace tudp::policy::alg {

torch::Tensor noisy_actions(const torch::Tensor& y_hat, int m, const TudpConfig& c, at::Generator& gen) {
  std::vector<int64_t> shape = y_hat.sizes().vec();
  shape.insert(shape.end() - 1, m);
  const auto opts = torch::TensorOptions().dtype(y_hat.dtype());
  const torch::Tensor n = torch::randn(shape, gen, opts);
  // the scale of each sample (one per action, [.., M, 1]): sigma, or for the first `near` of each row
  // l sqrt(2 / D) per axis, so that |y - y_hat| is about l sqrt(2) in any dimension D (l per axis in 2-D)
  std::vector<int64_t> sshape = shape;
  sshape.back() = 1;
  torch::Tensor s = torch::full(sshape, c.sigma, opts);
  const int near = static_cast<int>(std::lround(c.near_fraction * m));
  if (near > 0) {
    s.narrow(static_cast<int64_t>(s.dim()) - 2, 0, near)
        .fill_(c.radius * std::sqrt(2.0 / static_cast<double>(shape.back())));
  }
  return y_hat.unsqueeze(-2) + (s * n).to(y_hat.device());
}

torch::Tensor field_actions(const torch::Tensor& y_hat, int m, const TudpConfig& c, at::Generator& gen) {
  TudpConfig plain = c;
  plain.near_fraction = c.field_near_fraction;
  torch::Tensor y = noisy_actions(y_hat, m, plain, gen);
  const int64_t B = y_hat.size(0);
  const int64_t D = y_hat.size(1);
  const int starts = static_cast<int>(std::lround(c.start_fraction * m));
  const int others = static_cast<int>(std::lround(c.field_other_fraction * m));
  if (others > 0) {
    // another sample's action (another drawer's handle, another keyframe of the task) that the field
    // must leave for this row's label, which only its observation and instruction tell apart
    TudpConfig near = c;
    near.near_fraction = 1.0;
    const torch::Tensor pair = torch::randperm(B, gen, torch::TensorOptions().dtype(torch::kLong));
    y.narrow(1, m - starts - others, others).copy_(noisy_actions(y_hat.index({pair}), others, near, gen));
  }
  if (starts > 0) {
    const auto opts = torch::TensorOptions().dtype(y_hat.dtype());
    const torch::Tensor y0 = c.init_normal ? torch::randn({B, starts, D}, gen, opts)
                                           : torch::rand({B, starts, D}, gen, opts) * 2 - 1;
    y.narrow(1, m - starts, starts).copy_(y0);
  }
  return y;
}

torch::Tensor conditional_field(const torch::Tensor& y, const torch::Tensor& y_hat, const TudpConfig& c) {
  const torch::Tensor d = y - y_hat;
  if (!c.velocity_limited) return d;
  const torch::Tensor n = d.norm(2, -1, true);
  return c.velocity_limit * d / torch::clamp_min(n, c.velocity_limit);
}

torch::Tensor field_from_output(const torch::Tensor& y, const torch::Tensor& out, const TudpConfig& c) {
  if (c.field_output == "direct") return out;
  return conditional_field(y, out, c);
}

torch::Tensor score_label(const torch::Tensor& y, const torch::Tensor& y_hat, const TudpConfig& c) {
  return torch::exp(c.m * torch::relu((y - y_hat).norm(2, -1) - c.radius));
}

torch::Tensor action_weight(const torch::Tensor& s, const torch::Tensor& y, const torch::Tensor& y_hat,
                            const TudpConfig& c) {
  return 1.0 - s * torch::sign((y_hat - y).norm(2, -1) - c.radius);
}

torch::Tensor score_loss(const torch::Tensor& logits, const torch::Tensor& label, const TudpConfig& c) {
  if (c.score_loss == "l1") return (torch::sigmoid(logits) - label).abs();
  return torch::binary_cross_entropy_with_logits(logits, label, {}, {}, at::Reduction::None);
}

torch::Tensor position_weighted(const torch::Tensor& d, double w) {
  if (w == 1.0) return d;
  torch::Tensor scale = torch::ones({d.size(-1)}, d.options());
  scale.narrow(0, 0, std::min<int64_t>(3, d.size(-1))).fill_(w);
  return d * scale;
}

torch::Tensor noise_loss(const torch::Tensor& pred, const torch::Tensor& target, const TudpConfig& c) {
  const torch::Tensor d = position_weighted(pred - target, c.position_weight);
  if (c.noise_loss == "l1") return d.abs().sum(-1);
  const torch::Tensor sq = d.pow(2).sum(-1);
  return c.noise_loss == "squared" ? sq : torch::sqrt(sq + 1e-12);  // the norm, with a gradient at 0
}

Denoised tudp_denoise(const std::function<torch::Tensor(const torch::Tensor&)>& field, torch::Tensor y0,
                      int n, double delta, bool early) {
  Denoised r;
  r.y = std::move(y0);
  for (int t = 0; t < n; ++t) {
    const torch::Tensor next = r.y - field(r.y);
    const double step = (next - r.y).norm(2, -1).max().item<double>();
    r.y = next;
    r.iterations = t + 1;
    if (early && step < delta) break;
  }
  return r;
}

torch::Tensor alpha_bar_table(int T, int dims, int position_dims) {
  // scaled linear: betas = linspace(sqrt(1e-4), sqrt(0.02))^2
  const torch::Tensor b_lin =
      torch::pow(torch::linspace(std::sqrt(1e-4), std::sqrt(0.02), T, torch::kFloat64), 2);
  const torch::Tensor ab_lin = torch::cumprod(1.0 - b_lin, 0);
  // squared cosine (Nichol & Dhariwal), betas capped at 0.999
  auto f = [](double t) { return std::pow(std::cos((t + 0.008) / 1.008 * sim::kPi / 2), 2); };
  std::vector<double> b_cos(static_cast<size_t>(T));
  for (int i = 0; i < T; ++i)
    b_cos[static_cast<size_t>(i)] = std::min(1.0 - f((i + 1.0) / T) / f(static_cast<double>(i) / T), 0.999);
  const torch::Tensor ab_cos = torch::cumprod(1.0 - torch::tensor(b_cos, torch::kFloat64), 0);
  torch::Tensor table = torch::empty({T, dims}, torch::kFloat64);
  for (int d = 0; d < dims; ++d) table.select(1, d).copy_(d < position_dims ? ab_lin : ab_cos);
  return table.to(torch::kFloat32);
}

torch::Tensor q_sample(const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise,
                       const torch::Tensor& table) {
  const torch::Tensor ab = table.index_select(0, t.reshape({-1})).view(x0.sizes());
  return torch::sqrt(ab) * x0 + torch::sqrt(1.0 - ab) * noise;
}

torch::Tensor diffusion_sample(const std::function<torch::Tensor(const torch::Tensor&, int64_t)>& eps,
                               torch::Tensor x, int steps, const torch::Tensor& table, at::Generator& gen) {
  const int64_t T = table.size(0);
  const torch::Tensor tab = table.to(x.device());
  auto ab = [&](int64_t t) { return t < 0 ? torch::ones_like(tab[0]) : tab[t]; };
  if (steps >= T) {
    // ancestral DDPM over every timestep
    for (int64_t t = T - 1; t >= 0; --t) {
      const torch::Tensor a_t = ab(t), a_prev = ab(t - 1);
      const torch::Tensor alpha = a_t / a_prev, beta = 1.0 - alpha;
      const torch::Tensor e = eps(x, t);
      const torch::Tensor x0 = torch::clamp((x - torch::sqrt(1.0 - a_t) * e) / torch::sqrt(a_t), -1.0, 1.0);
      // the posterior mean from x0 and x_t
      const torch::Tensor mean = (torch::sqrt(a_prev) * beta / (1.0 - a_t)) * x0 +
                                 (torch::sqrt(alpha) * (1.0 - a_prev) / (1.0 - a_t)) * x;
      if (t > 0) {
        const torch::Tensor var = beta * (1.0 - a_prev) / (1.0 - a_t);
        const torch::Tensor z =
            torch::randn(x.sizes(), gen, torch::TensorOptions().dtype(x.dtype())).to(x.device());
        x = mean + torch::sqrt(var) * z;
      } else {
        x = mean;
      }
    }
    return x;
  }
  // DDIM (eta = 0) on `steps` evenly spaced timesteps from T-1 down to 0
  std::vector<int64_t> ts;
  for (int k = 0; k < steps; ++k) {
    ts.push_back(steps == 1 ? T - 1
                            : static_cast<int64_t>(
                                  std::llround((T - 1) * (1.0 - static_cast<double>(k) / (steps - 1)))));
  }
  for (size_t k = 0; k < ts.size(); ++k) {
    const int64_t t = ts[k], t_prev = k + 1 < ts.size() ? ts[k + 1] : -1;
    const torch::Tensor a_t = ab(t), a_prev = ab(t_prev);
    const torch::Tensor e = eps(x, t);
    const torch::Tensor x0 = torch::clamp((x - torch::sqrt(1.0 - a_t) * e) / torch::sqrt(a_t), -1.0, 1.0);
    x = torch::sqrt(a_prev) * x0 +
        torch::sqrt(1.0 - a_prev) * ((x - torch::sqrt(a_t) * x0) / torch::sqrt(1.0 - a_t));
  }
  return x;
}

}  // namespace tudp::policy::alg
