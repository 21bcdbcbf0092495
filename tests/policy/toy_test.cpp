// The toy problem of TUDP.md: k = 3 successful actions in R^2 for one fixed observation, labels drawn
// uniformly among them. It checks the mathematics without a simulator: the time-unified field with
// action-wise training denoises into a neighbourhood of a successful action within a few
// iterations; without it the field at a successful action is biased by the other modes; the DDPM
// baseline with 2 DDIM steps ends farther away than TUDP with 2 iterations.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "policy/algorithms.h"

namespace tudp::policy {
namespace {

// three successful actions on a circle of radius 0.8: far enough apart (relative to sigma = 0.5) for
// the ideal field to bring 96 % of starts within l in 5 iterations, close enough for the modes to
// bias each other without lambda (the ideal field's bias at a mode is then 0.018)
const float kModes[3][2] = {{0.0F, 0.8F}, {-0.69282F, -0.4F}, {0.69282F, -0.4F}};

torch::Tensor modes() {
  return torch::from_blob(const_cast<float*>(&kModes[0][0]), {3, 2}).clone();
}

// labels drawn uniformly among the modes
torch::Tensor labels(int n, at::Generator& gen) {
  const torch::Tensor idx = torch::randint(0, 3, {n}, gen, torch::kLong);
  return modes().index_select(0, idx);
}

torch::nn::Sequential mlp(int in, int out) {
  return torch::nn::Sequential(torch::nn::Linear(in, 128), torch::nn::SiLU(), torch::nn::Linear(128, 128),
                               torch::nn::SiLU(), torch::nn::Linear(128, out));
}

// distance of each point to its nearest mode
torch::Tensor nearest(const torch::Tensor& y) {
  return torch::cdist(y, modes()).amin(1);
}

struct Toy {
  torch::nn::Sequential net = mlp(2, 2), score = mlp(2, 1);
  TudpConfig c;
  // eps_theta(y): the MLP's output read as the config's field_output says
  torch::Tensor field(const torch::Tensor& y) { return alg::field_from_output(y, net->forward(y), c); }
};

// the defaults, but the squared norm in L_noise: its minimiser is the mean field of the paper's
// analysis, whose bias at the successful actions (without lambda) these tests measure; the default
// norm gives a median field, whose bias is smaller and harder to see. The MLP's output is the field
// itself (field_output "direct"): these tests are about the field the paper defines, not the output
// layer of our network (with "target" the MLP's point D came out biased by about 0.03 at each mode,
// lambda or not, on the toy's sigma-only phase-2 samples)
TudpConfig toy_config() {
  TudpConfig c;
  c.noise_loss = "squared";
  c.field_output = "direct";
  return c;
}

// TUDP's two phases on the toy (or phase 2 alone with lambda = 1 when !action_wise)
Toy train_tudp(const TudpConfig& c, int steps, std::uint64_t seed) {
  torch::manual_seed(seed);
  at::Generator gen = at::detail::createCPUGenerator(seed);
  Toy t;
  t.c = c;
  if (c.action_wise) {
    torch::optim::Adam opt(t.score->parameters(), torch::optim::AdamOptions(2e-3));
    for (int s = 0; s < steps; ++s) {
      const torch::Tensor lab = labels(64, gen);
      const torch::Tensor y = alg::noisy_actions(lab, 4, c, gen);
      const torch::Tensor y_hat = lab.unsqueeze(1).expand_as(y);
      const torch::Tensor loss =
          alg::score_loss(t.score->forward(y).squeeze(-1), alg::score_label(y, y_hat, c), c).mean();
      opt.zero_grad();
      loss.backward();
      opt.step();
    }
  }
  torch::optim::Adam opt(t.net->parameters(), torch::optim::AdamOptions(2e-3));
  TudpConfig plain = c;  // phase 2 samples at sigma only: the paper's setting, in which its bias shows
  plain.near_fraction = 0.0;
  for (int s = 0; s < steps; ++s) {
    const torch::Tensor lab = labels(64, gen);
    const torch::Tensor y = alg::noisy_actions(lab, 4, plain, gen);
    const torch::Tensor y_hat = lab.unsqueeze(1).expand_as(y);
    torch::Tensor lambda = torch::ones({64, 4});
    if (c.action_wise) {
      torch::NoGradGuard g;
      lambda = alg::action_weight(torch::sigmoid(t.score->forward(y).squeeze(-1)), y, y_hat, c);
    }
    const torch::Tensor target = lambda.unsqueeze(-1) * alg::conditional_field(y, y_hat, c);
    const torch::Tensor loss = alg::noise_loss(t.field(y), target, c).mean();
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  return t;
}

TEST(ToyTest, TudpDenoisesToASuccessfulActionWithinFiveIterations) {
  TudpConfig c = toy_config();
  Toy t = train_tudp(c, 2000, 1);
  torch::NoGradGuard g;
  at::Generator gen = at::detail::createCPUGenerator(99);
  // starts spread over the normalised action space
  const torch::Tensor y0 = torch::rand({1000, 2}, gen) * 2 - 1;
  auto field = [&](const torch::Tensor& y) { return t.field(y); };
  const alg::Denoised d = alg::tudp_denoise(field, y0, 5, c.delta, false);
  const double within = (nearest(d.y) < c.radius).to(torch::kFloat).mean().item<double>();
  EXPECT_GE(within, 0.95) << "fraction of starts within l of a successful action after 5 iterations";
  // early termination stops below delta and says how many iterations it used
  const alg::Denoised e = alg::tudp_denoise(field, d.y, 50, 0.02, true);
  EXPECT_LT(e.iterations, 50);
  EXPECT_GE(e.iterations, 1);
}

TEST(ToyTest, WithoutActionWiseTrainingTheFieldIsBiasedAtTheSuccessfulActions) {
  TudpConfig with = toy_config(), without = toy_config();
  without.action_wise = false;
  Toy b = train_tudp(without, 2500, 2), a = train_tudp(with, 2500, 2);
  torch::NoGradGuard g;
  // the field's mean over a disc of radius l/2 around each successful action: a pull towards the
  // action averages out there (it is odd about it), a bias by the other modes does not
  at::Generator dg = at::detail::createCPUGenerator(5);
  const torch::Tensor angle = torch::rand({256}, dg) * 2 * M_PI,
                      radius = torch::sqrt(torch::rand({256}, dg)) * 0.05;
  const torch::Tensor disc = torch::stack({radius * torch::cos(angle), radius * torch::sin(angle)}, 1);
  auto bias = [&](Toy& t) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) sum += t.field(modes()[k].unsqueeze(0) + disc).mean(0).norm().item<double>();
    return sum / 3;
  };
  const double bias_without = bias(b);
  // the ideal field without lambda is 0.018 off at these actions; the one with lambda is 0
  EXPECT_GT(bias_without, 0.01) << "the field at the successful actions without action-wise training";
  // and the bias keeps its denoised actions off the successful ones: fewer end within l/4
  at::Generator sg = at::detail::createCPUGenerator(11);
  const torch::Tensor y0 = torch::rand({1000, 2}, sg) * 2 - 1;
  auto end_within = [&](Toy& t, double r) {
    auto field = [&](const torch::Tensor& y) { return t.field(y); };
    return (nearest(alg::tudp_denoise(field, y0, 20, 0.0, false).y) < r)
        .to(torch::kFloat)
        .mean()
        .item<double>();
  };
  const double with_lambda = end_within(a, 0.025), without_lambda = end_within(b, 0.025);
  EXPECT_GT(with_lambda, 0.5) << "with action-wise training, denoised actions end on a successful one";
  EXPECT_LT(without_lambda, 0.5 * with_lambda)
      << "without, the bias holds them off (" << without_lambda << ")";
}

TEST(ToyTest, DdpmWithTwoDdimStepsEndsFartherThanTudpWithTwoIterations) {
  TudpConfig c = toy_config();
  Toy t = train_tudp(c, 2000, 3);
  // the baseline: eps(x_t, t) on the same labels, 100 timesteps
  torch::manual_seed(3);
  at::Generator gen = at::detail::createCPUGenerator(3);
  const int T = 100;
  const torch::Tensor table = alg::alpha_bar_table(T, 2, 2);
  torch::nn::Sequential net = mlp(3, 2);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(2e-3));
  for (int s = 0; s < 2000; ++s) {
    const torch::Tensor x0 = labels(256, gen);
    const torch::Tensor ts = torch::randint(0, T, {256}, gen, torch::kLong);
    const torch::Tensor noise = torch::randn({256, 2}, gen);
    const torch::Tensor xt = alg::q_sample(x0, ts, noise, table);
    const torch::Tensor in = torch::cat({xt, ts.to(torch::kFloat).unsqueeze(-1) / T}, 1);
    const torch::Tensor loss = (net->forward(in) - noise).abs().mean();
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  torch::NoGradGuard g;
  at::Generator sg = at::detail::createCPUGenerator(7);
  const torch::Tensor x = torch::randn({1000, 2}, sg);
  auto eps = [&](const torch::Tensor& xt, int64_t ts) {
    return net->forward(torch::cat({xt, torch::full({xt.size(0), 1}, static_cast<float>(ts) / T)}, 1));
  };
  const double ddim2 = nearest(alg::diffusion_sample(eps, x, 2, table, sg)).mean().item<double>();
  const double ddpm100 = nearest(alg::diffusion_sample(eps, x, 100, table, sg)).mean().item<double>();
  auto field = [&](const torch::Tensor& y) { return t.field(y); };
  const double tudp2 = nearest(alg::tudp_denoise(field, x, 2, c.delta, false).y).mean().item<double>();
  EXPECT_GT(ddim2, tudp2) << "DDIM 2 steps " << ddim2 << " vs TUDP 2 iterations " << tudp2;
  EXPECT_LT(ddpm100, ddim2) << "the baseline itself improves with steps (" << ddpm100 << ")";
}

TEST(ToyTest, ConditionalFieldIsVelocityLimited) {
  TudpConfig c = toy_config();
  const torch::Tensor y = torch::tensor({{3.0F, 4.0F}, {0.1F, 0.0F}}), y_hat = torch::zeros({2, 2});
  const torch::Tensor f = alg::conditional_field(y, y_hat, c);
  EXPECT_NEAR(f[0].norm().item<double>(), 0.5, 1e-6) << "far away: the step is v";
  EXPECT_NEAR(f[1][0].item<double>(), 0.1, 1e-6) << "close: the full distance, one step home";
  EXPECT_NEAR(alg::score_label(y, y_hat, c)[1].item<double>(), 1.0, 1e-6);
  EXPECT_LT(alg::score_label(y, y_hat, c)[0].item<double>(), 1e-20);
}

TEST(ToyTest, TargetOutputIsTheLimitedFieldTowardsThePoint) {
  // the network's output read as the point the field leads to: at y_hat it gives exactly the
  // conditional field, within v however far the point; "direct" passes the output through
  TudpConfig c;
  ASSERT_EQ(c.field_output, "target") << "the default";
  at::Generator gen = at::detail::createCPUGenerator(3);
  const torch::Tensor y = torch::randn({64, 9}, gen) * 2, y_hat = torch::randn({64, 9}, gen);
  EXPECT_TRUE(torch::allclose(alg::field_from_output(y, y_hat, c), alg::conditional_field(y, y_hat, c)));
  EXPECT_LE(alg::field_from_output(y, y_hat * 100, c).norm(2, -1).max().item<double>(), 0.5 + 1e-6);
  const torch::Tensor near = y + 0.1 * torch::randn({64, 9}, gen).clamp(-1, 1) / 3;
  EXPECT_TRUE(torch::allclose(alg::field_from_output(near, y, c), near - y))
      << "within v: one step to the point";
  c.velocity_limited = false;
  EXPECT_TRUE(torch::allclose(alg::field_from_output(y, y_hat, c), y - y_hat)) << "no limit: y - D";
  c.field_output = "direct";
  EXPECT_TRUE(torch::equal(alg::field_from_output(y, y_hat, c), y_hat));
}

TEST(ToyTest, PhaseTwosOtherShareLiesNearAnotherRowsLabel) {
  // B rows with labels far apart (9-D): along each row a quarter near its own label, a quarter at
  // sigma, a quarter near one other row's label (a pairing of the rows) and a quarter from N(0, I)
  TudpConfig c;
  c.field_near_fraction = 0.25;
  c.field_other_fraction = 0.25;
  c.start_fraction = 0.25;
  const int64_t B = 64;
  at::Generator gen = at::detail::createCPUGenerator(5);
  const torch::Tensor y_hat = torch::randn({B, 9}, gen) * 20;
  const torch::Tensor y = alg::field_actions(y_hat, 16, c, gen);
  ASSERT_EQ(y.sizes(), (std::vector<int64_t>{B, 16, 9}));
  // each sample's nearest label and its distance
  const torch::Tensor d = torch::cdist(y.reshape({B * 16, 9}), y_hat).reshape({B, 16, B});
  const auto [dist, nearest] = d.min(-1);
  const torch::Tensor own = torch::arange(B).unsqueeze(1);
  const double near_scale = c.radius * std::sqrt(2.0);  // about l sqrt(2) from the label
  EXPECT_TRUE(nearest.narrow(1, 0, 8).eq(own).all().item<bool>()) << "near and sigma: their own label";
  EXPECT_LT(dist.narrow(1, 0, 4).max().item<double>(), 3 * near_scale);
  EXPECT_GT(dist.narrow(1, 4, 4).mean().item<double>(), 4 * near_scale) << "sigma: farther out";
  const torch::Tensor other = nearest.narrow(1, 8, 4);
  EXPECT_LT(dist.narrow(1, 8, 4).max().item<double>(), 3 * near_scale) << "near another label";
  EXPECT_TRUE(other.eq(other.select(1, 0).unsqueeze(1)).all().item<bool>()) << "one partner per row";
  EXPECT_TRUE(std::get<0>(torch::sort(other.select(1, 0))).equal(torch::arange(B)))
      << "the partners are a pairing of the rows: every label once";
  EXPECT_LT(other.select(1, 0).eq(torch::arange(B)).sum().item<int64_t>(), B / 4) << "mostly another row";
  const torch::Tensor starts = y.narrow(1, 12, 4);
  EXPECT_NEAR(starts.mean().item<double>(), 0.0, 0.15) << "the start distribution, not the labels";
  EXPECT_NEAR(starts.std().item<double>(), 1.0, 0.1);
  // with no other share the sampling is noisy_actions' at field_near_fraction, draw for draw
  c.field_other_fraction = 0;
  c.start_fraction = 0;
  at::Generator a = at::detail::createCPUGenerator(9), b = at::detail::createCPUGenerator(9);
  TudpConfig plain = c;
  plain.near_fraction = c.field_near_fraction;
  EXPECT_TRUE(alg::field_actions(y_hat, 16, c, a).equal(alg::noisy_actions(y_hat, 16, plain, b)));
}

}  // namespace
}  // namespace tudp::policy
