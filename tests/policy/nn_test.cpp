// The networks' pieces that have mathematics of their own: the rotary 3-D position encoding, the
// surface normals of a point map, the instruction's modulation of the scene (model.language_film) and
// the anchored readout's logits.
#include "policy/nn.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tudp::policy::nn {
namespace {

TEST(NnTest, RotaryEncodingRotatesEachAxisPairByItsPositionAndFrequency) {
  // head width 16: three parts of 4 (pairs (0, 2), (1, 3) of each part), 4 dimensions unrotated; the
  // two frequencies of a part at the wavelengths given (the default 2 and 0.1, and the range used
  // before ModelConfig::rotary_wavelengths, 2 and 200)
  at::Generator gen = at::detail::createCPUGenerator(1);
  const torch::Tensor x = torch::randn({1, 1, 2, 16}, gen), pos = torch::randn({1, 2, 3}, gen);
  for (const std::vector<double>& wavelengths :
       {std::vector<double>{2.0, 0.1}, std::vector<double>{2.0, 200.0}}) {
    const torch::Tensor r =
        wavelengths[1] == 0.1 ? rope3d(x, pos) : rotate(x, rotary_tables(pos, 16, wavelengths));
    for (int l = 0; l < 2; ++l) {
      for (int axis = 0; axis < 3; ++axis) {
        for (int i = 0; i < 2; ++i) {
          const double f = 2 * M_PI / wavelengths[static_cast<size_t>(i)];
          const double a = pos[0][l][axis].item<double>() * f;
          const int j = axis * 4 + i, k = j + 2;
          const double x1 = x[0][0][l][j].item<double>(), x2 = x[0][0][l][k].item<double>();
          EXPECT_NEAR(r[0][0][l][j].item<double>(), x1 * std::cos(a) - x2 * std::sin(a), 1e-4)
              << wavelengths[1];
          EXPECT_NEAR(r[0][0][l][k].item<double>(), x1 * std::sin(a) + x2 * std::cos(a), 1e-4)
              << wavelengths[1];
        }
      }
      for (int j = 12; j < 16; ++j) EXPECT_EQ(r[0][0][l][j].item<float>(), x[0][0][l][j].item<float>());
    }
  }
}

TEST(NnTest, PointNormalsOfAPlaneAreItsNormal) {
  // a tilted plane z = 0.5 x + 0.2 y sampled on a grid: every normal is +-(-0.5, -0.2, 1) / norm
  const torch::Tensor u = torch::linspace(-1, 1, 8).view({1, 8}).expand({8, 8});
  const torch::Tensor v = torch::linspace(-1, 1, 8).view({8, 1}).expand({8, 8});
  const torch::Tensor xyz = torch::stack({u, v, 0.5 * u + 0.2 * v}).unsqueeze(0);  // [1, 3, 8, 8]
  const torch::Tensor n = point_normals(xyz);
  ASSERT_EQ(n.sizes(), xyz.sizes());
  const torch::Tensor expected = torch::tensor({-0.5F, -0.2F, 1.0F}) / std::sqrt(1.29F);
  const torch::Tensor cosine = (n * expected.view({1, 3, 1, 1})).sum(1).abs();
  EXPECT_TRUE(torch::allclose(cosine, torch::ones_like(cosine), 1e-4, 1e-4)) << n;
  // a translation leaves them (they carry which way a face looks, not where it is)
  EXPECT_TRUE(torch::allclose(point_normals(xyz + 0.3), n, 1e-4, 1e-4));
}

TEST(NnTest, RotaryAttentionLogitsDependOnRelativePositionsOnly) {
  at::Generator gen = at::detail::createCPUGenerator(2);
  const torch::Tensor q = torch::randn({2, 4, 5, 16}, gen), k = torch::randn({2, 4, 7, 16}, gen);
  const torch::Tensor qp = torch::rand({2, 5, 3}, gen) * 2 - 1, kp = torch::rand({2, 7, 3}, gen) * 2 - 1;
  const torch::Tensor shift = torch::tensor({0.3F, -0.7F, 0.45F}).view({1, 1, 3});
  auto logits = [](const torch::Tensor& a, const torch::Tensor& b) {
    return torch::matmul(a, b.transpose(2, 3));
  };
  const torch::Tensor l0 = logits(rope3d(q, qp), rope3d(k, kp));
  const torch::Tensor l1 = logits(rope3d(q, qp + shift), rope3d(k, kp + shift));
  EXPECT_TRUE(torch::allclose(l0, l1, 1e-4, 1e-4)) << "a common shift leaves every logit";
  EXPECT_FALSE(torch::allclose(l0, logits(rope3d(q, qp + shift), rope3d(k, kp)), 1e-3, 1e-3))
      << "a shift of the queries alone changes them";
  EXPECT_TRUE(torch::allclose(rope3d(q, qp).norm(2, -1), q.norm(2, -1), 1e-5, 1e-5)) << "a rotation";
}

// a batch of one observation (two cameras of 16 px, a flat table at z = 0.1) with the given words
Batch one_observation(const std::vector<int64_t>& words) {
  Batch b;
  b.image = torch::zeros({1, 2, 6, 16, 16});
  b.image.narrow(2, 0, 3).fill_(0.5);
  b.image.narrow(2, 5, 1).fill_(0.1);
  b.history = torch::zeros({1, 3, 10});
  b.words = torch::zeros({1, 24}, torch::kInt64);
  for (std::size_t i = 0; i < words.size(); ++i) b.words[0][static_cast<int64_t>(i)] = words[i];
  return b;
}

// the model of one_observation's batches: two cameras of 16 px
ModelConfig tiny_model() {
  ModelConfig c;
  c.cameras = {"front", "wrist"};
  c.image_size = c.encoder_size = 16;
  return c;
}

TEST(NnTest, LanguageFilmStartsAsTheIdentityAndThenMakesTheSceneDependOnTheInstruction) {
  ModelConfig c = tiny_model();
  torch::manual_seed(3);
  Encoder plain(c, 10);
  c.language_film = true;
  torch::manual_seed(3);
  Encoder film(c, 10);
  torch::NoGradGuard g;
  const Batch top = one_observation({1, 2, 3}), middle = one_observation({1, 4, 3});
  // without it the scene tokens and anchors never see the words
  EXPECT_TRUE(torch::equal(plain->forward(top).scene, plain->forward(middle).scene));
  EXPECT_TRUE(torch::equal(plain->forward(top).anchor.narrow(1, 0, 32),
                           plain->forward(middle).anchor.narrow(1, 0, 32)));
  // at the start the modulation is the identity: the same tokens as a plain encoder's weights give
  film->c1->weight.copy_(plain->c1->weight);
  film->c2->weight.copy_(plain->c2->weight);
  film->c3->weight.copy_(plain->c3->weight);
  film->fine->weight.copy_(plain->fine->weight);
  for (auto* m : {&film->c1, &film->c2, &film->c3, &film->fine}) (*m)->bias.zero_();
  for (auto* m : {&plain->c1, &plain->c2, &plain->c3, &plain->fine}) (*m)->bias.zero_();
  film->camera_embed.copy_(plain->camera_embed);
  EXPECT_TRUE(torch::allclose(film->forward(top).scene, plain->forward(top).scene));
  EXPECT_TRUE(torch::equal(film->forward(top).scene, film->forward(middle).scene));
  // once trained (here: any weights) two instructions give two scenes and two sets of anchors
  film->language_film->weight.normal_(0.0, 0.5);
  EXPECT_FALSE(torch::allclose(film->forward(top).scene, film->forward(middle).scene));
  EXPECT_FALSE(torch::allclose(film->forward(top).anchor, film->forward(middle).anchor));
}

TEST(NnTest, SceneLanguageLayersStartAsTheIdentityAndThenMakeTheSceneReadTheInstruction) {
  ModelConfig c = tiny_model();
  torch::manual_seed(5);
  Encoder plain(c, 10);
  c.scene_language_layers = 2;
  torch::manual_seed(5);
  Encoder reads(c, 10);  // the same weights as plain's, and the layers registered after them
  ASSERT_TRUE(reads->scene_language);
  EXPECT_EQ(reads->scene_language->size(), 2u);
  EXPECT_FALSE(plain->scene_language);
  torch::NoGradGuard g;
  const Batch top = one_observation({1, 2, 3}), middle = one_observation({1, 4, 3});
  // new layers change nothing: the plain encoder's tokens and anchors, whatever the words
  const Encoded p = plain->forward(top), r = reads->forward(top);
  EXPECT_TRUE(torch::equal(r.scene, p.scene));
  EXPECT_TRUE(torch::equal(r.anchor, p.anchor));
  EXPECT_TRUE(torch::equal(reads->forward(middle).scene, r.scene));
  // with weights in the output layers every scene token and every anchor of the finer grid depends on
  // which words it read; the past poses' anchors (after the scene's) do not
  for (const auto& layer : *reads->scene_language) {
    auto* l = layer->as<SceneLanguageLayer>();
    l->words_attn->wo->weight.normal_(0.0, 0.5);
    l->ff2->weight.normal_(0.0, 0.5);
  }
  const Encoded a = reads->forward(top), b = reads->forward(middle);
  const int64_t n_scene = a.scene.size(1), n_fine = a.anchor.size(1) - c.history;
  EXPECT_EQ(n_fine, 4 * n_scene);                                               // anchor_stride 4
  const torch::Tensor scene_moved = (a.scene - b.scene).abs().amax(-1) > 1e-6;  // [1, N]
  const torch::Tensor anchor_moved = (a.anchor - b.anchor).abs().amax(-1) > 1e-6;
  EXPECT_TRUE(scene_moved.all().item<bool>());
  EXPECT_TRUE(anchor_moved.narrow(1, 0, n_fine).all().item<bool>());
  EXPECT_FALSE(anchor_moved.narrow(1, n_fine, c.history).any().item<bool>());
  // the padding after the words is not read: its embeddings changed, the tokens are the same
  reads->word_pos.narrow(0, 3, reads->word_pos.size(0) - 3).normal_(0.0, 1.0);
  EXPECT_TRUE(torch::allclose(reads->forward(top).scene, a.scene, 1e-5, 1e-6));
  reads->word_pos.narrow(0, 0, 1).normal_(0.0, 1.0);
  EXPECT_FALSE(torch::allclose(reads->forward(top).scene, a.scene, 1e-5, 1e-6));
}

TEST(NnTest, ContextFirstReadsTheInstructionBeforeTheScene) {
  // one fusion layer written out in both orders: model.context_first gives context, then scene, then
  // the feed-forward; the default scene, then context
  const ModelConfig c = tiny_model();
  torch::manual_seed(4);
  Encoder enc(c, 10);
  torch::NoGradGuard g;
  const Encoded e = enc->forward(one_observation({1, 2, 3}));
  at::Generator gen = at::detail::createCPUGenerator(6);
  const torch::Tensor q = torch::randn({1, 5, c.width}, gen);
  const Rotary rot =
      rotary_tables(torch::rand({1, 5, 3}, gen) * 2 - 1, c.width / c.heads, c.rotary_wavelengths);
  for (bool first : {false, true}) {
    torch::manual_seed(7);
    FusionLayer layer(c.width, c.heads, c.ffn_mult, first);
    auto scene = [&](const torch::Tensor& x) {
      return x + layer->scene(layer->n1(x), e.scene, rot, e.scene_rotary, torch::Tensor());
    };
    auto context = [&](const torch::Tensor& x) {
      return x + layer->context(layer->n2(x), e.context, Rotary(), Rotary(), e.context_pad);
    };
    auto ff = [&](const torch::Tensor& x) { return x + layer->ff2(torch::gelu(layer->ff1(layer->n3(x)))); };
    const torch::Tensor expected = first ? ff(scene(context(q))) : ff(context(scene(q)));
    const torch::Tensor other = first ? ff(context(scene(q))) : ff(scene(context(q)));
    const torch::Tensor out = layer->forward(q, rot, e, torch::Tensor());
    EXPECT_TRUE(torch::allclose(out, expected, 1e-5, 1e-6)) << "context_first " << first;
    EXPECT_FALSE(torch::allclose(out, other, 1e-3, 1e-3))
        << "context_first " << first << ": the order matters";
  }
}

TEST(NnTest, TheReadoutsLogitsAreTheQueriesAgainstEachAnchorsKeyAndRepeatTheirGradientsExactly) {
  // the readout applies the keys' two linear maps to the queries instead of the anchors; the logits
  // and every gradient must be those of the keys written out, k = wk(a) + pos2(gelu(pos1(p))), and
  // the same bits each time whatever the freed memory held (an earlier form of the product read
  // memory LibTorch had not written: NaN losses that came and went)
  torch::manual_seed(5);
  AnchorReadout r(16, 0.5, true);
  at::Generator gen = at::detail::createCPUGenerator(2);
  const torch::Tensor h0 = torch::randn({3, 4, 16}, gen), a0 = torch::randn({3, 40, 16}, gen);
  Encoded e;
  e.anchor_pos = torch::randn({3, 40, 3}, gen);
  e.equivariant = true;
  auto run = [&](bool explicit_keys, bool with_position) {
    {
      // freed memory full of NaN, for the next allocations to find
      const torch::Tensor junk = torch::full({3, 4, 40 * 64}, NAN);
    }
    const torch::Tensor h = h0.clone().requires_grad_(), a = a0.clone().requires_grad_();
    e.anchor = a;
    for (auto& p : r->parameters()) p.mutable_grad() = torch::Tensor();
    torch::Tensor logits;
    const AnchorReadout::Impl::Out o = r->forward(h, e, &logits);
    if (explicit_keys) {
      const torch::Tensor k = r->wk(a) + r->pos2(torch::gelu(r->pos1(without_xy(e.anchor_pos, true))));
      logits = torch::matmul(r->wq(h), k.transpose(1, 2)) / 4.0;
    }
    torch::Tensor loss = logits.pow(2).sum();
    if (with_position) loss = loss + o.position.sum();
    loss.backward();
    std::vector<torch::Tensor> out = {logits.detach(), h.grad(), a.grad()};
    for (auto& p : r->parameters()) out.push_back(p.grad().defined() ? p.grad() : torch::zeros_like(p));
    return out;
  };
  const std::vector<torch::Tensor> folded = run(false, false), keys = run(true, false);
  ASSERT_EQ(folded.size(), keys.size());
  for (size_t i = 0; i < folded.size(); ++i)
    EXPECT_TRUE(torch::allclose(folded[i], keys[i], 1e-4, 1e-5)) << "tensor " << i;
  const std::vector<torch::Tensor> first = run(false, true);
  for (int rep = 0; rep < 5; ++rep) {
    const std::vector<torch::Tensor> again = run(false, true);
    for (size_t i = 0; i < first.size(); ++i) {
      ASSERT_FALSE(again[i].isnan().any().item<bool>()) << "tensor " << i << ", repeat " << rep;
      EXPECT_TRUE(torch::equal(again[i], first[i])) << "tensor " << i << ", repeat " << rep;
    }
  }
}

}  // namespace
}  // namespace tudp::policy::nn
