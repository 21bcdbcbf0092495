#include "policy/nn.h"

#include <cmath>

#include "sim/angles.h"

namespace tudp::policy::nn {

namespace F = torch::nn::functional;

Batch Batch::to(const torch::Device& d) const {
  Batch b;
  b.image = image.to(d);
  b.history = history.to(d);
  b.words = words.to(d);
  if (target.defined()) b.target = target.to(d);
  if (open.defined()) b.open = open.to(d);
  if (collide.defined()) b.collide = collide.to(d);
  if (focus.defined()) b.focus = focus.to(d);
  if (has_focus.defined()) b.has_focus = has_focus.to(d);
  if (paraphrase_words.defined()) b.paraphrase_words = paraphrase_words.to(d);
  if (paraphrase_count.defined()) b.paraphrase_count = paraphrase_count.to(d);
  if (object.defined()) b.object = object.to(d);
  if (at_start.defined()) b.at_start = at_start.to(d);
  return b;
}

Batch Batch::index(const torch::Tensor& rows) const {
  Batch b;
  b.image = image.index_select(0, rows);
  b.history = history.index_select(0, rows);
  b.words = words.index_select(0, rows);
  if (target.defined()) b.target = target.index_select(0, rows);
  if (open.defined()) b.open = open.index_select(0, rows);
  if (collide.defined()) b.collide = collide.index_select(0, rows);
  if (focus.defined()) b.focus = focus.index_select(0, rows);
  if (has_focus.defined()) b.has_focus = has_focus.index_select(0, rows);
  if (paraphrase_words.defined()) b.paraphrase_words = paraphrase_words.index_select(0, rows);
  if (paraphrase_count.defined()) b.paraphrase_count = paraphrase_count.index_select(0, rows);
  if (object.defined()) b.object = object.index_select(0, rows);
  if (at_start.defined()) b.at_start = at_start.index_select(0, rows);
  return b;
}

torch::Tensor without_xy(const torch::Tensor& x, bool on) {
  if (!on) return x;
  torch::Tensor mask = torch::ones({x.size(-1)}, x.options());
  mask.narrow(0, 0, 2).zero_();
  return x * mask;
}

Rotary rotary_tables(const torch::Tensor& pos, int64_t D, const std::vector<double>& wavelengths) {
  // pos [B, L, 3] in normalised workspace units (about [-1, 1]); three even parts of D, one per
  // axis, each rotated pairwise (first half with second half) at geometric frequencies; dimensions
  // left over (D not a multiple of 6) pass unrotated
  const int64_t part = (D / 3) & ~int64_t{1}, half = part / 2, rest = D - 3 * part;
  const int64_t B = pos.size(0), L = pos.size(1);
  const auto opts = pos.options();
  // frequency 2 pi / wavelength, the wavelengths geometric from the first to the last
  const double first = wavelengths.at(0), last = wavelengths.at(1);
  const torch::Tensor freq =
      (2 * sim::kPi / first) *
      torch::pow(first / last, torch::arange(half, opts) / std::max<int64_t>(1, half - 1));
  const torch::Tensor a = pos.unsqueeze(-1) * freq;  // [B, L, 3, half]
  const torch::Tensor c = torch::cos(a), s = torch::sin(a);
  Rotary r;
  r.cos = torch::cat({c, c}, -1).reshape({B, L, 3 * part});
  r.sin = torch::cat({-s, s}, -1).reshape({B, L, 3 * part});
  if (rest > 0) {
    r.cos = torch::cat({r.cos, torch::ones({B, L, rest}, opts)}, -1);
    r.sin = torch::cat({r.sin, torch::zeros({B, L, rest}, opts)}, -1);
  }
  r.cos = r.cos.unsqueeze(1);
  r.sin = r.sin.unsqueeze(1);
  std::vector<int64_t> swap(static_cast<size_t>(D));
  for (int64_t i = 0; i < D; ++i) {
    const int64_t axis = i / std::max<int64_t>(1, part), k = i - axis * part;
    swap[static_cast<size_t>(i)] = i >= 3 * part ? i : axis * part + (k < half ? k + half : k - half);
  }
  r.swap = torch::tensor(swap, torch::TensorOptions().dtype(torch::kLong).device(pos.device()));
  return r;
}

torch::Tensor rotate(const torch::Tensor& x, const Rotary& r) {
  return x * r.cos + x.index_select(3, r.swap) * r.sin;
}

torch::Tensor rope3d(const torch::Tensor& x, const torch::Tensor& pos) {
  return rotate(x, rotary_tables(pos, x.size(3)));
}

CrossAttentionImpl::CrossAttentionImpl(int width, int heads_, bool rotary_) : heads(heads_), rotary(rotary_) {
  wq = register_module("wq", torch::nn::Linear(width, width));
  wk = register_module("wk", torch::nn::Linear(width, width));
  wv = register_module("wv", torch::nn::Linear(width, width));
  wo = register_module("wo", torch::nn::Linear(width, width));
}

torch::Tensor CrossAttentionImpl::forward(const torch::Tensor& q_in, const torch::Tensor& kv,
                                          const Rotary& q_rot, const Rotary& kv_rot,
                                          const torch::Tensor& pad) {
  const int64_t B = q_in.size(0), M = q_in.size(1), N = kv.size(1), W = q_in.size(2), D = W / heads;
  auto split = [&](const torch::Tensor& t, int64_t L) { return t.view({B, L, heads, D}).transpose(1, 2); };
  torch::Tensor q = split(wq(q_in), M), k = split(wk(kv), N), v = split(wv(kv), N);
  if (rotary) {
    q = rotate(q, q_rot);
    k = rotate(k, kv_rot);
  }
  torch::Tensor logits =
      torch::matmul(q, k.transpose(2, 3)) / std::sqrt(static_cast<double>(D));  // [B, H, M, N]
  if (pad.defined()) logits = logits.masked_fill(pad.view({B, 1, 1, N}), -1e9);
  const torch::Tensor a = torch::softmax(logits, -1);
  return wo(torch::matmul(a, v).transpose(1, 2).reshape({B, M, W}));
}

FusionLayerImpl::FusionLayerImpl(int width, int heads, int ffn_mult, bool context_before_scene)
    : context_first(context_before_scene) {
  n1 = register_module("n1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  n2 = register_module("n2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  n3 = register_module("n3", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  scene = register_module("scene", CrossAttention(width, heads, true));
  context = register_module("context", CrossAttention(width, heads, false));
  ff1 = register_module("ff1", torch::nn::Linear(width, width * ffn_mult));
  ff2 = register_module("ff2", torch::nn::Linear(width * ffn_mult, width));
}

torch::Tensor FusionLayerImpl::forward(torch::Tensor q, const Rotary& q_rot, const Encoded& e,
                                       const torch::Tensor& film) {
  auto modulate = [&](const torch::Tensor& x) {
    if (!film.defined()) return x;
    const auto ss = film.chunk(2, -1);
    return x * (1 + ss[0]) + ss[1];
  };
  auto read_context = [&](const torch::Tensor& x) {
    return x + context(modulate(n2(x)), e.context, Rotary(), Rotary(), e.context_pad);
  };
  if (context_first) q = read_context(q);
  q = q + scene(modulate(n1(q)), e.scene, q_rot, e.scene_rotary, torch::Tensor());
  if (!context_first) q = read_context(q);
  q = q + ff2(torch::gelu(ff1(modulate(n3(q)))));
  return q;
}

SceneLanguageLayerImpl::SceneLanguageLayerImpl(int width, int heads, int ffn_mult) {
  n1 = register_module("n1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  n2 = register_module("n2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  words_attn = register_module("words_attn", CrossAttention(width, heads, false));
  ff1 = register_module("ff1", torch::nn::Linear(width, width * ffn_mult));
  ff2 = register_module("ff2", torch::nn::Linear(width * ffn_mult, width));
  torch::NoGradGuard g;
  for (auto* out : {&words_attn->wo, &ff2}) {
    (*out)->weight.zero_();
    (*out)->bias.zero_();
  }
}

torch::Tensor SceneLanguageLayerImpl::forward(const torch::Tensor& x_in, const torch::Tensor& words,
                                              const torch::Tensor& pad) {
  const torch::Tensor x = x_in + words_attn(n1(x_in), words, Rotary(), Rotary(), pad);
  return x + ff2(torch::gelu(ff1(n2(x))));
}

FusionImpl::FusionImpl(const ModelConfig& c)
    : head_width(c.width / c.heads), wavelengths(c.rotary_wavelengths) {
  embed = register_module("embed", torch::nn::Linear(kActionDim, c.width));
  layers = register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < c.cross_layers; ++i)
    layers->push_back(FusionLayer(c.width, c.heads, c.ffn_mult, c.context_first));
  out_norm = register_module("out_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.width})));
}

torch::Tensor FusionImpl::forward(const torch::Tensor& y, const Encoded& e, const torch::Tensor& film) {
  // the action's query sits at its own (normalised) position
  const Rotary rot = rotary_tables(y.narrow(2, 0, 3), head_width, wavelengths);
  torch::Tensor q = embed(without_xy(y, e.equivariant));
  for (const auto& layer : *layers) q = layer->as<FusionLayer>()->forward(q, rot, e, film);
  return out_norm(q);
}

torch::Tensor point_normals(const torch::Tensor& xyz) {
  const int64_t S = xyz.size(3), R = xyz.size(2);
  torch::Tensor du = xyz.narrow(3, 1, S - 1) - xyz.narrow(3, 0, S - 1);
  torch::Tensor dv = xyz.narrow(2, 1, R - 1) - xyz.narrow(2, 0, R - 1);
  du = torch::cat({du, du.narrow(3, S - 2, 1)}, 3);
  dv = torch::cat({dv, dv.narrow(2, R - 2, 1)}, 2);
  // the cross product by components: torch::cross along dim 1 of these maps took 10x as long (110 ms
  // for a batch of 32 x 4 cameras at 64 px on 2 cores, against 11 ms)
  const auto a = du.unbind(1), b = dv.unbind(1);
  const torch::Tensor n =
      torch::stack({a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}, 1);
  return n * torch::rsqrt((n * n).sum(1, true) + 1e-16);
}

EncoderImpl::EncoderImpl(const ModelConfig& c, int vocabulary_size)
    : cameras(static_cast<int>(c.cameras.size())),
      head_width(c.width / c.heads),
      equivariant(c.equivariant),
      normals(c.geometry == "normals"),
      anchor_stride(c.anchor_stride),
      history_anchors(c.history_anchors),
      anchors_in_workspace(c.anchors_in_workspace),
      wavelengths(c.rotary_wavelengths) {
  const int w = c.width;
  c1 = register_module("c1", torch::nn::Conv2d(torch::nn::Conv2dOptions(6, 16, 3).stride(2).padding(1)));
  c2 = register_module("c2", torch::nn::Conv2d(torch::nn::Conv2dOptions(16, 32, 3).stride(2).padding(1)));
  c3 = register_module("c3", torch::nn::Conv2d(torch::nn::Conv2dOptions(32, w, 3).stride(2).padding(1)));
  g1 = register_module("g1", torch::nn::GroupNorm(4, 16));
  g2 = register_module("g2", torch::nn::GroupNorm(4, 32));
  camera_embed = register_parameter("camera_embed", torch::randn({cameras, w}) * 0.02);
  word_pos = register_parameter("word_pos", torch::randn({c.max_words, w}) * 0.02);
  words = register_module("words", torch::nn::Embedding(vocabulary_size, w));
  proprio = register_module("proprio", torch::nn::Linear(10, w));
  if (anchor_stride == 4)
    fine = register_module("fine", torch::nn::Conv2d(torch::nn::Conv2dOptions(32, w, 1)));
  // last, so that without it every other parameter starts as before
  if (c.history_order) history_slot = register_parameter("history_slot", torch::randn({c.history, w}) * 0.02);
  if (c.language_film) {
    language_film = register_module("language_film", torch::nn::Linear(w, 2 * 32));
    torch::NoGradGuard g;
    language_film->weight.zero_();  // the identity at the start
    language_film->bias.zero_();
  }
  if (c.scene_language_layers > 0) {
    scene_language = register_module("scene_language", torch::nn::ModuleList());
    for (int i = 0; i < c.scene_language_layers; ++i)
      scene_language->push_back(SceneLanguageLayer(w, c.heads, c.ffn_mult));
  }
}

Encoded EncoderImpl::forward(const Batch& b) {
  const int64_t B = b.image.size(0), C = b.image.size(1), S = b.image.size(3);
  torch::Tensor x = b.image.view({B * C, 6, S, S});
  const torch::Tensor xyz = x.narrow(1, 3, 3);
  if (normals) {
    // colour, which way each surface faces (its normal's x and y) and height
    x = torch::cat({x.narrow(1, 0, 3), point_normals(xyz).narrow(1, 0, 2), xyz.narrow(1, 2, 1)}, 1);
  } else if (equivariant) {
    // the CNN sees colour and height, not where on the table a patch lies
    torch::Tensor mask = torch::ones({1, 6, 1, 1}, x.options());
    mask.narrow(1, 3, 2).zero_();
    x = x * mask;
  }
  torch::Tensor f = torch::relu(g1(c1(x)));
  torch::Tensor f2 = g2(c2(f));  // [B*C, 32, S/4, S/4]
  const torch::Tensor lang = words(b.words) + word_pos.unsqueeze(0);
  if (language_film) {
    // the instruction's mean word (padding left out) scales and shifts every camera's features
    const torch::Tensor used = b.words.ne(0).unsqueeze(-1).to(lang.scalar_type());  // [B, L, 1]
    const torch::Tensor mean = (lang * used).sum(1) / torch::clamp_min(used.sum(1), 1.0);
    const auto gb = language_film(mean)
                        .view({B, 1, 2, 32, 1, 1})
                        .expand({B, C, 2, 32, 1, 1})
                        .reshape({B * C, 2, 32, 1, 1});
    f2 = f2 * (1 + gb.select(1, 0)) + gb.select(1, 1);
  }
  f2 = torch::relu(f2);
  f = c3(f2);  // [B*C, W, S/8, S/8]
  const int64_t W = f.size(1);
  // a feature map [B*C, W, h, w] as tokens [B, C*h*w, W], each with its camera's embedding
  auto tokens = [&](const torch::Tensor& m) {
    const int64_t n = m.size(2) * m.size(3);
    return (m.view({B, C, W, n}).permute({0, 1, 3, 2}) + camera_embed.view({1, C, 1, W}))
        .reshape({B, C * n, W});
  };
  // each token's position: the mean point of its stride x stride patch
  auto points = [&](int64_t stride) {
    const int64_t n = (S / stride) * (S / stride);
    return F::avg_pool2d(xyz, F::AvgPool2dFuncOptions(stride))
        .view({B, C, 3, n})
        .permute({0, 1, 3, 2})
        .reshape({B, C * n, 3});
  };
  Encoded e;
  e.scene = tokens(f);
  if (scene_language) {
    const torch::Tensor pad = b.words.eq(0);
    torch::Tensor read = e.scene;
    for (const auto& layer : *scene_language)
      read = layer->as<SceneLanguageLayer>()->forward(read, lang, pad);
    // what each token took from the words, back on its map, for the finer anchors inside it
    const torch::Tensor change = (read - e.scene)
                                     .view({B, C, f.size(2) * f.size(3), W})
                                     .permute({0, 1, 3, 2})
                                     .reshape({B * C, W, f.size(2), f.size(3)});
    f = f + change;
    e.scene = read;
  }
  e.scene_pos = points(8);
  e.scene_rotary = rotary_tables(e.scene_pos, head_width, wavelengths);
  torch::Tensor hist = proprio(without_xy(b.history, equivariant));
  if (history_slot.defined()) hist = hist + history_slot.narrow(0, 0, b.history.size(1)).unsqueeze(0);
  e.context = torch::cat({lang, hist}, 1);
  e.context_pad = torch::cat(
      {b.words.eq(0), torch::zeros({B, b.history.size(1)}, b.words.options().dtype(torch::kBool))}, 1);
  if (fine) {
    // a 4-px grid: the second convolution's features plus those of the token each point lies in
    const torch::Tensor up = F::interpolate(
        f, F::InterpolateFuncOptions().scale_factor(std::vector<double>{2.0, 2.0}).mode(torch::kNearest));
    e.anchor = tokens(fine(f2) + up);  // [B*C, W, S/4, S/4] as tokens
    e.anchor_pos = points(4);
  } else {
    e.anchor = e.scene;
    e.anchor_pos = e.scene_pos;
  }
  if (anchors_in_workspace) e.anchor_off = (e.anchor_pos.abs() > 1.0).any(-1);
  if (history_anchors) {
    e.anchor = torch::cat({e.anchor, hist}, 1);
    e.anchor_pos = torch::cat({e.anchor_pos, b.history.narrow(2, 0, 3)}, 1);
    if (e.anchor_off.defined()) {
      e.anchor_off =
          torch::cat({e.anchor_off, torch::zeros({B, b.history.size(1)}, e.anchor_off.options())}, 1);
    }
  }
  e.equivariant = equivariant;
  return e;
}

AnchorReadoutImpl::AnchorReadoutImpl(int width, double offset_scale, bool read_features, double window_,
                                     int votes)
    : scale(offset_scale), window(window_) {
  if (read_features) read = register_module("read", torch::nn::Linear(width, width));
  if (votes > 0) {
    vote_anchor = register_module("vote_anchor", torch::nn::Linear(width, votes));
    vote_query = register_module("vote_query", torch::nn::Linear(width, votes));
    vote_out = register_module("vote_out", torch::nn::Linear(votes, 3));
  }
  wq = register_module("wq", torch::nn::Linear(width, width));
  wk = register_module("wk", torch::nn::Linear(width, width));
  pos1 = register_module("pos1", torch::nn::Linear(3, width));
  pos2 = register_module("pos2", torch::nn::Linear(width, width));
  offset = register_module("offset", torch::nn::Linear(width, 3));
  // start with no offset: the first positions are anchors themselves
  torch::NoGradGuard g;
  offset->weight.mul_(0.1);
  offset->bias.zero_();
  if (vote_out) {
    vote_out->weight.mul_(0.1);
    vote_out->bias.zero_();
  }
}

torch::Tensor anchor_loss(const torch::Tensor& logits, const Encoded& e, const torch::Tensor& target,
                          double tau, const torch::Tensor& rows) {
  const torch::Tensor d2 = (e.anchor_pos - target.unsqueeze(1)).pow(2).sum(-1);    // [B, A]
  const torch::Tensor label = torch::softmax(-d2 / (tau * tau), -1).unsqueeze(1);  // [B, 1, A]
  const torch::Tensor ce = -(label * torch::log_softmax(logits, -1)).sum(-1);      // [B, M]
  if (!rows.defined()) return ce.mean();
  const torch::Tensor w = rows.view({-1, 1}).expand_as(ce);
  return (ce * w).sum() / torch::clamp_min(w.sum(), 1.0);
}

AnchorReadoutImpl::Out AnchorReadoutImpl::forward(const torch::Tensor& h, const Encoded& e,
                                                  torch::Tensor* out_logits) {
  // each anchor's key from its feature and its position, so that a query can prefer "the lowest
  // handle" as well as "a handle": k = wk(anchor) + pos2(g), g = gelu(pos1(position)). The two
  // linear maps are applied to the M queries instead of the A anchors (q . (W a + b) = (W^T q) . a +
  // q . b): the same logits to float rounding, without two [A, W] x [W, W] products per sample and
  // their gradients (a tenth of a TUDP training step at 1,032 anchors and 16 queries)
  const torch::Tensor q = wq(h);                                                       // [B, M, W]
  const torch::Tensor g = torch::gelu(pos1(without_xy(e.anchor_pos, e.equivariant)));  // [B, A, W]
  // g's term as [B, A, M] turned round: with g as the second factor (q' g^T), LibTorch 1.13's
  // gradient for g read memory it had not written (NaN losses that came and went from run to run);
  // q . b by a product and a sum, not a matrix-vector product
  const torch::Tensor position_term = torch::matmul(g, torch::matmul(q, pos2->weight).transpose(1, 2));
  torch::Tensor logits = (torch::matmul(torch::matmul(q, wk->weight), e.anchor.transpose(1, 2)) +
                          position_term.transpose(1, 2) + (q * (wk->bias + pos2->bias)).sum(-1, true)) /
                         std::sqrt(static_cast<double>(h.size(2)));  // [B, M, A]
  if (e.anchor_off.defined()) logits = logits.masked_fill(e.anchor_off.unsqueeze(1), -1e9);
  torch::Tensor weights;
  if (window > 0) {
    // the anchors within the window of each query's most attended one
    const int64_t B = logits.size(0), M = logits.size(1);
    const torch::Tensor top = logits.argmax(-1);  // [B, M]
    const torch::Tensor rows = torch::arange(B, top.options()).unsqueeze(1).expand({B, M});
    const torch::Tensor centre = e.anchor_pos.index({rows, top});                               // [B, M, 3]
    const torch::Tensor d2 = (e.anchor_pos.unsqueeze(1) - centre.unsqueeze(2)).pow(2).sum(-1);  // [B, M, A]
    weights = torch::softmax(logits.masked_fill(d2 > window * window, -1e9), -1);
  } else {
    weights = torch::softmax(logits, -1);
  }
  if (out_logits) *out_logits = logits;
  Out o;
  o.h = read ? h + read(torch::matmul(weights, e.anchor)) : h;
  if (vote_out) {
    // each anchor's proposal from its feature and the query, [B, M, A, 3]; their weighted mean
    const torch::Tensor hidden =
        torch::gelu(vote_anchor(e.anchor).unsqueeze(1) + vote_query(h).unsqueeze(2));  // [B, M, A, k]
    const torch::Tensor proposals = e.anchor_pos.unsqueeze(1) + scale * torch::tanh(vote_out(hidden));
    o.position = (weights.unsqueeze(-1) * proposals).sum(2);
  } else {
    o.position = torch::matmul(weights, e.anchor_pos) + scale * torch::tanh(offset(o.h));  // [B, M, 3]
  }
  return o;
}

namespace {

// the heads over the last fusion layer's query h: the action (its position from the anchored readout
// when there is one, which also gives the query the other heads read) and the gripper logits
std::pair<torch::Tensor, torch::Tensor> action_heads(const torch::Tensor& h, const Encoded& e,
                                                     AnchorReadout anchor, torch::nn::Linear eps_out,
                                                     torch::nn::Linear grip_out,
                                                     torch::Tensor* anchor_logits) {
  if (!anchor) return {eps_out(h), grip_out(h)};
  const AnchorReadout::Impl::Out r = anchor->forward(h, e, anchor_logits);
  return {torch::cat({r.position, eps_out(r.h).narrow(2, 3, kActionDim - 3)}, 2), grip_out(r.h)};
}

}  // namespace

TudpNetImpl::TudpNetImpl(const ModelConfig& c, int vocabulary_size) {
  encoder = register_module("encoder", Encoder(c, vocabulary_size));
  eps_fusion = register_module("eps_fusion", Fusion(c));
  score_fusion = register_module("score_fusion", Fusion(c));
  eps_out = register_module("eps_out", torch::nn::Linear(c.width, kActionDim));
  grip_out = register_module("grip_out", torch::nn::Linear(c.width, 2));
  score_out = register_module("score_out", torch::nn::Linear(c.width, 1));
  if (c.position_readout == "anchored")
    anchor = register_module(
        "anchor", AnchorReadout(c.width, c.offset_scale, c.anchor_features, c.anchor_window, c.anchor_votes));
}

std::pair<torch::Tensor, torch::Tensor> TudpNetImpl::field(const Encoded& e, const torch::Tensor& y,
                                                           torch::Tensor* anchor_logits) {
  return action_heads(eps_fusion(y, e, torch::Tensor()), e, anchor, eps_out, grip_out, anchor_logits);
}

torch::Tensor TudpNetImpl::score_logits(const Encoded& e, const torch::Tensor& y) {
  return score_out(score_fusion(y, e, torch::Tensor())).squeeze(-1);
}

DdpmNetImpl::DdpmNetImpl(const ModelConfig& c, int vocabulary_size) : width(c.width) {
  encoder = register_module("encoder", Encoder(c, vocabulary_size));
  fusion = register_module("fusion", Fusion(c));
  t1 = register_module("t1", torch::nn::Linear(c.width, c.width));
  t2 = register_module("t2", torch::nn::Linear(c.width, 2 * c.width));
  eps_out = register_module("eps_out", torch::nn::Linear(c.width, kActionDim));
  grip_out = register_module("grip_out", torch::nn::Linear(c.width, 2));
  if (c.position_readout == "anchored")
    anchor = register_module(
        "anchor", AnchorReadout(c.width, c.offset_scale, c.anchor_features, c.anchor_window, c.anchor_votes));
}

std::pair<torch::Tensor, torch::Tensor> DdpmNetImpl::forward(const Encoded& e, const torch::Tensor& y,
                                                             const torch::Tensor& t,
                                                             torch::Tensor* anchor_logits) {
  // sinusoidal timestep features, then an MLP to a per-layer scale and shift
  const int64_t half = width / 2;
  const torch::Tensor freq = torch::exp(-std::log(10000.0) * torch::arange(half, y.options()) / half);
  const torch::Tensor a = t.to(y.dtype()).unsqueeze(-1) * freq;
  const torch::Tensor emb = torch::cat({torch::sin(a), torch::cos(a)}, -1);
  const torch::Tensor film = t2(torch::silu(t1(emb)));
  return action_heads(fusion(y, e, film), e, anchor, eps_out, grip_out, anchor_logits);
}

}  // namespace tudp::policy::nn
