// Internal to policy/ (includes torch): the networks. An observation encoder shared by every branch,
// and fusion modules in which the noisy action, placed at its own 3-D position, cross-attends to the
// scene tokens with a rotary relative 3-D position encoding, and to the instruction and
// proprioception tokens. Scene keys and values are computed once per observation; the M noisy actions
// of an observation are its M queries (exact: every layer is cross-attention or per-query).
#pragma once

#include <torch/torch.h>

#include "policy/config.h"

namespace tudp::policy::nn {

inline constexpr int kActionDim = 9;  // normalised position (3) + 6-D rotation

// The tensors of a batch of observations (and, for training, targets).
struct Batch {
  torch::Tensor image;    // [B, C, 6, S, S] rgb in [0, 1] and normalised world xyz
  torch::Tensor history;  // [B, H, 10] normalised pose (9) and gripper open of past keyframes
  torch::Tensor words;    // [B, L] int64 word ids (0 = padding)
  torch::Tensor target;   // [B, 9] normalised action
  torch::Tensor open;     // [B] 1 = open
  torch::Tensor collide;  // [B] 1 = ignore collisions
  // with target: [B, 3] the normalised Sample::focus (the target's position where it has none) and
  // [B] 1 where it has one
  torch::Tensor focus, has_focus;
  // training only, when the samples carry their episodes' paraphrases: [B, P, L] word ids of each
  // and [B] how many each has (the rest of P is padding)
  torch::Tensor paraphrase_words, paraphrase_count;
  // training only, when every camera of every sample has its object mask: [B, C, S, S] bool, whether
  // an encoder pixel shows one of the task's objects (the most of its image pixels do); with targets:
  // [B] bool, whether the observation is the episode's start (its only past pose the start pose)
  torch::Tensor object, at_start;
  Batch to(const torch::Device& d) const;
  Batch index(const torch::Tensor& rows) const;
};

// The rotation of rope3d for a set of positions, as full-width tables: x rotated is
// x * cos + swap(x) * sin, swap exchanging the two halves of each axis' part (leftover dimensions:
// cos 1, sin 0). Computed once per set of positions and shared by every layer and branch.
struct Rotary {
  torch::Tensor cos, sin;  // [B, 1, L, D]
  torch::Tensor swap;      // [D] int64, the permutation
};
// the tables for positions pos [B, L, 3] and head width D, at wavelengths spaced geometrically from
// wavelengths[0] to wavelengths[1] (normalised units; ModelConfig::rotary_wavelengths)
Rotary rotary_tables(const torch::Tensor& pos, int64_t D,
                     const std::vector<double>& wavelengths = {2.0, 0.1});
// x [B, heads, L, D] rotated by the tables of its L positions
torch::Tensor rotate(const torch::Tensor& x, const Rotary& r);

// What the encoder gives the fusion modules.
struct Encoded {
  torch::Tensor scene;        // [B, N, W]
  torch::Tensor scene_pos;    // [B, N, 3] normalised
  Rotary scene_rotary;        // of scene_pos, for the head width
  torch::Tensor context;      // [B, Lc, W] instruction words and history
  torch::Tensor context_pad;  // [B, Lc] bool, true = padding
  // what an anchored position readout chooses among: the scene tokens (or, with anchor_stride 4, the
  // finer grid) and, with history_anchors, the past keyframe poses
  torch::Tensor anchor;      // [B, A, W] features
  torch::Tensor anchor_pos;  // [B, A, 3] normalised positions
  torch::Tensor anchor_off;  // [B, A] bool, true = not to be chosen (anchors_in_workspace); or undefined
  bool equivariant = false;  // ModelConfig::equivariant: embeddings see no x and y
};

// The anchor supervision (ModelConfig::anchor_loss): cross-entropy of the readout's logits [B, M, A]
// against soft labels softmax(-|anchor - target|^2 / tau^2) over the anchors [B, A, 3] around each
// row's target position [B, 3] (normalised units), the mean over rows and queries; with `rows` [B]
// (1 = supervised), over those rows only (none: 0).
torch::Tensor anchor_loss(const torch::Tensor& logits, const Encoded& e, const torch::Tensor& target,
                          double tau, const torch::Tensor& rows = {});

// x [..., D] with its first two components (x and y) zeroed when `on`; else x itself
torch::Tensor without_xy(const torch::Tensor& x, bool on);

// The anchored position readout (ModelConfig::position_readout): the query h chooses among the
// anchors by attention over their features and positions; the position is the attention-weighted
// mean of the anchors' positions plus offset_scale tanh(offset(h)).
// With read_features (ModelConfig::anchor_features), the chosen anchors' mean feature is added to h
// (through `read`) before the offset, and the sum is what the other heads take.
// With a window (ModelConfig::anchor_window), both means run over the anchors within `window` of the
// query's most attended anchor.
// With votes (ModelConfig::anchor_votes), each anchor proposes its position plus
// offset_scale tanh(vote_out(gelu(vote_anchor(anchor) + vote_query(h)))) and the position is the
// weighted mean of the proposals; `offset` is then unused.
struct AnchorReadoutImpl : torch::nn::Module {
  AnchorReadoutImpl(int width, double offset_scale, bool read_features = false, double window = 0.0,
                    int votes = 0);
  struct Out {
    torch::Tensor position;  // [B, M, 3]
    torch::Tensor h;         // [B, M, W]: the query the other heads read
  };
  // h [B, M, W]; the attention logits over the anchors [B, M, A] into `logits` if given
  Out forward(const torch::Tensor& h, const Encoded& e, torch::Tensor* logits = nullptr);
  torch::nn::Linear wq{nullptr}, wk{nullptr}, pos1{nullptr}, pos2{nullptr}, offset{nullptr}, read{nullptr};
  torch::nn::Linear vote_anchor{nullptr}, vote_query{nullptr}, vote_out{nullptr};
  double scale;
  double window;  // ModelConfig::anchor_window; 0 = the mean over every anchor
};
TORCH_MODULE(AnchorReadout);

// x [B, heads, L, D] rotated by positions pos [B, L, 3]: D is split into three equal even parts, one
// per axis, each rotated pairwise at geometric frequencies (leftover dimensions pass unrotated);
// q.k then depends on relative positions only. rotate(x, rotary_tables(pos, D)), default wavelengths.
torch::Tensor rope3d(const torch::Tensor& x, const torch::Tensor& pos);

struct CrossAttentionImpl : torch::nn::Module {
  CrossAttentionImpl(int width, int heads, bool rotary);
  // q [B, M, W] attends to kv [B, N, W]; their rotations when rotary; pad [B, N] true = ignore
  // (optional)
  torch::Tensor forward(const torch::Tensor& q, const torch::Tensor& kv, const Rotary& q_rot,
                        const Rotary& kv_rot, const torch::Tensor& pad);
  torch::nn::Linear wq{nullptr}, wk{nullptr}, wv{nullptr}, wo{nullptr};
  int heads;
  bool rotary;
};
TORCH_MODULE(CrossAttention);

struct FusionLayerImpl : torch::nn::Module {
  // context_first: the query reads the instruction and history before the scene (ModelConfig)
  FusionLayerImpl(int width, int heads, int ffn_mult, bool context_first);
  // film: [B, M, 2W] scale and shift of the query after each norm (the baseline's timestep), or undefined
  torch::Tensor forward(torch::Tensor q, const Rotary& q_rot, const Encoded& e, const torch::Tensor& film);
  bool context_first;
  torch::nn::LayerNorm n1{nullptr}, n2{nullptr}, n3{nullptr};
  CrossAttention scene{nullptr}, context{nullptr};
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
};
TORCH_MODULE(FusionLayer);

// model.scene_language_layers: the scene tokens x [B, N, W] read the instruction's words [B, L, W]
// (pad [B, L] true = padding): x + attention(norm(x), words), then + feed-forward(norm(x)); both
// output layers start at zero, so a new layer is the identity
struct SceneLanguageLayerImpl : torch::nn::Module {
  SceneLanguageLayerImpl(int width, int heads, int ffn_mult);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& words, const torch::Tensor& pad);
  torch::nn::LayerNorm n1{nullptr}, n2{nullptr};
  CrossAttention words_attn{nullptr};
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
};
TORCH_MODULE(SceneLanguageLayer);

// one fusion ("alignment") module: the action query through the layers
struct FusionImpl : torch::nn::Module {
  FusionImpl(const ModelConfig& c);
  torch::Tensor forward(const torch::Tensor& y, const Encoded& e, const torch::Tensor& film);  // y [B, M, 9]
  torch::nn::Linear embed{nullptr};
  torch::nn::ModuleList layers;
  torch::nn::LayerNorm out_norm{nullptr};
  int64_t head_width;
  std::vector<double> wavelengths;
};
TORCH_MODULE(Fusion);

// the unit surface normals [N, 3, S, S] of a map of points xyz [N, 3, S, S], from the cross product
// of its differences along rows and columns (the last row and column repeat their neighbours')
torch::Tensor point_normals(const torch::Tensor& xyz);

struct EncoderImpl : torch::nn::Module {
  EncoderImpl(const ModelConfig& c, int vocabulary_size);
  Encoded forward(const Batch& b);
  torch::nn::Conv2d c1{nullptr}, c2{nullptr}, c3{nullptr};
  torch::nn::Conv2d fine{nullptr};  // anchor_stride 4: the second convolution's features to the width
  torch::nn::GroupNorm g1{nullptr}, g2{nullptr};
  torch::Tensor camera_embed, word_pos;
  torch::Tensor history_slot;                     // [history, W] with model.history_order, else undefined
  torch::nn::Linear language_film{nullptr};       // model.language_film: words to 2 x 32 (scale, shift)
  torch::nn::ModuleList scene_language{nullptr};  // model.scene_language_layers, or null
  torch::nn::Embedding words{nullptr};
  torch::nn::Linear proprio{nullptr};
  int cameras;
  int64_t head_width;
  bool equivariant;
  bool normals;
  int anchor_stride;
  bool history_anchors;
  bool anchors_in_workspace;
  std::vector<double> wavelengths;
};
TORCH_MODULE(Encoder);

// TUDP: the unified field eps(x, y) with the gripper heads, and the discrimination score s(x, y),
// each with its own fusion module over the shared encoder.
struct TudpNetImpl : torch::nn::Module {
  TudpNetImpl(const ModelConfig& c, int vocabulary_size);
  // the unified branch's output [B, M, 9] (eps, or the point it leads to: alg::field_from_output)
  // and gripper logits [B, M, 2] (open, ignore collisions)
  // (the anchored readout's logits [B, M, A] into `anchor_logits` if given)
  std::pair<torch::Tensor, torch::Tensor> field(const Encoded& e, const torch::Tensor& y,
                                                torch::Tensor* anchor_logits = nullptr);
  torch::Tensor score_logits(const Encoded& e, const torch::Tensor& y);  // [B, M]; s = sigmoid
  Encoder encoder{nullptr};
  Fusion eps_fusion{nullptr}, score_fusion{nullptr};
  torch::nn::Linear eps_out{nullptr}, grip_out{nullptr}, score_out{nullptr};
  AnchorReadout anchor{nullptr};  // when the position readout is anchored
};
TORCH_MODULE(TudpNet);

// The time-varying baseline: the same encoder and fusion, the timestep embedded (sinusoidal, MLP)
// and modulating every layer (FiLM).
struct DdpmNetImpl : torch::nn::Module {
  DdpmNetImpl(const ModelConfig& c, int vocabulary_size);
  // t [B, M] integer timesteps; the prediction [B, M, 9] (eps, or x0 with ddpm.prediction sample)
  // and gripper logits [B, M, 2]
  std::pair<torch::Tensor, torch::Tensor> forward(const Encoded& e, const torch::Tensor& y,
                                                  const torch::Tensor& t,
                                                  torch::Tensor* anchor_logits = nullptr);
  Encoder encoder{nullptr};
  Fusion fusion{nullptr};
  torch::nn::Linear t1{nullptr}, t2{nullptr};
  torch::nn::Linear eps_out{nullptr}, grip_out{nullptr};
  AnchorReadout anchor{nullptr};  // when the position readout is anchored
  int width;
};
TORCH_MODULE(DdpmNet);

}  // namespace tudp::policy::nn
