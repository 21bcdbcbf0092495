// Every setting of the policies (TUDP.md), as plain structs with defaults, one JSON adapter, and a
// YAML reader that overlays a file on the defaults. The resolved config is saved in every checkpoint
// and beside every run, so any result can be traced to its settings.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "policy/methods.h"
#include "sim/pose.h"
#include "sim/rng.h"

namespace tudp::policy {

struct ModelConfig {
  std::vector<std::string> cameras = {"front", "left_shoulder", "right_shoulder", "wrist"};
  int image_size = 128;   // what observations come at
  int encoder_size = 64;  // images are area-averaged to this before the CNN (ENVIRONMENT.md's budget)
  int width = 64;         // token width
  int heads = 4;
  int cross_layers = 2;  // cross-attention layers of each fusion module
  int ffn_mult = 2;
  int history = 3;     // keyframe gripper poses of proprioception
  int max_words = 24;  // instruction tokens kept
  // the action space: positions normalised to [-1, 1] by these bounds (m, world frame)
  sim::Vec3 workspace_lo = sim::Vec3(-0.3, -0.5, 0.6);
  sim::Vec3 workspace_hi = sim::Vec3(0.7, 0.5, 1.6);
  // How the action's position comes out of the last fusion layer: "anchored", a point of the scene
  // chosen by attention (the softmax-weighted mean of the scene tokens' and the past keyframes'
  // positions, the query against each anchor's feature and position) plus a bounded offset
  // (offset_scale tanh(.), normalised units), or "absolute", regressed by a linear layer. Act3D, RVT
  // and PerAct choose the position among scene locations; an absolute regression from 10 demos
  // learned the demos' positions, not where the handle is (our choice of a continuous form, so that
  // both denoising formulations keep a point output; TUDP needs field_output target, the baseline
  // ddpm.prediction sample)
  std::string position_readout = "anchored";
  // Translation-equivariant in the table plane: absolute x and y enter the network only through the
  // rotary relative attention and the anchors' positions; the CNN, the action and history embeddings
  // and the anchors' keys see z, the rotation and the gripper but not x and y. Then the features are
  // the same wherever the scene lies on the table and an anchored position moves with the scene (the
  // baseline's noisy x_t is scaled, so it is nearly, not exactly, equivariant). With x and y in every
  // input, 10 demos of open_drawer were fitted to 0.3 cm and missed validation samples by 6 cm, mostly
  // in y: the network had learned where the demos' chests stood (our choice; off = every input absolute)
  bool equivariant = true;
  double offset_scale = 0.5;
  // Supervision of the anchored readout's choice (both methods): anchor_loss times the cross-entropy of
  // its attention against soft labels over the anchors, softmax(-d^2 / anchor_tau^2) with d each
  // anchor's distance to the label's position (normalised units; 0.1 = 5 cm). Act3D and PerAct
  // classify the position among scene locations; a softmax-weighted mean learned from the regression
  // alone stayed diffuse on 10 demos of open_drawer (validation keyframes 6 cm off, pulled towards the
  // demos' mean). 0 = off
  double anchor_loss = 0.0;
  double anchor_tau = 0.1;
  // Where that supervision points: "keyframe" (default, round 1's), every label's own position, which
  // for a keyframe in free space (an approach) is air; or "interaction", only on samples whose target
  // prepares a grasp or release at a later keyframe (an approach), towards that keyframe's position
  // (Sample::focus, on the handle), so that the readout looks at the handle and the offset carries the
  // approach's distance from it; other samples are not supervised (our choice)
  std::string anchor_target = "keyframe";
  // The rotary encoding's wavelengths (normalised units, 2 = the 1 m workspace): each axis' part of a
  // head rotates at frequencies spaced geometrically from the first wavelength to the last. Before
  // this setting the range ran from 2 to 200 (nothing shorter than the workspace, so relative attention
  // could not tell points 5 cm apart; older checkpoints load with it); now 2 down to 0.1 (5 cm)
  std::vector<double> rotary_wavelengths = {2.0, 0.1};
  // The pixels per anchor of the anchored readout at encoder_size: 8, one per scene token (8 x 8
  // anchors per camera at 64 px, about 10 cm each at the front camera), or 4, a finer grid (16 x 16
  // per camera) whose features add the second convolution's to the token's they lie in, coarse to fine
  // as in Act3D; the fusion still attends to the 8-px tokens
  int anchor_stride = 4;
  // What the CNN sees of the geometry besides colour: "xyz", the normalised world points (x and y
  // zeroed when equivariant), or "normals", the points' surface normals in place of x and y (z kept).
  // A normal is translation-invariant and says which way a face looks, which the chest's yaw and the
  // approach direction need; without them the equivariant CNN saw colour and height only
  std::string geometry = "normals";
  // Whether the past keyframe poses are anchors besides the scene points. The start pose is the same
  // in every episode, so it is a fixed point the readout can add a memorised offset to
  bool history_anchors = true;
  // Whether each past pose's token carries its place in the window (a learned embedding per slot,
  // the last = the pose the hand is at now). Without it the past poses are a set of linear
  // embeddings of their height, rotation and gripper (x and y too when not equivariant), and which of
  // them is the present, the approach just reached or the grasp just closed, is left to be inferred
  bool history_order = false;
  // Whether the instruction modulates what the CNN sees (FiLM): the mean of the instruction's word
  // embeddings gives a per-channel scale and shift of the second convolution's features, before
  // their ReLU, so that the scene tokens and the anchors the readout chooses among depend on which
  // object the instruction names. Without it the instruction reaches the action query alone (context
  // tokens in each fusion layer's softmax) and the anchors' keys are the same whatever it says; on 10
  // demos of open_drawer one seed of three opened the bottom drawer when told the middle one (round
  // 12). 3D Diffuser Actor cross-attends its scene tokens to the instruction. Starts as the identity
  bool language_film = false;
  // Whether each fusion layer's action query reads the context (the instruction's words and the past
  // poses) before the scene, not after. The query carries the iterate's own position (rotary), so
  // the first layer's scene attention, which comes before any word, looks around wherever the
  // iterate lies: an iterate between two drawers' handles read the nearer one whatever the
  // instruction said (round 17: on open_drawer the first keyframe, from the episode's start, was off
  // by 3-10 cm at heights between two handles, every later one by 1-3 cm). 3D Diffuser Actor
  // conditions every layer on its instruction and history first. On open_drawer's 10 scenes (round
  // 17's E56, six seeds) TUDP's first actions went to another drawer in 7 % of val episodes, not
  // 12-15 %, and its members succeeded in 65 % of them, not 59 %; the baseline's did not change.
  // Default off (the order before; the presets were not rerun with it)
  bool context_first = false;
  // Layers in which every scene token reads the instruction (0 = off): each a residual cross-attention
  // from the tokens to the instruction's words, then a feed-forward, both starting as the identity
  // (their output layers zeroed). The change each token takes reaches the finer grid's anchors inside
  // it too, so that what the action query and the readout choose among depends on which object the
  // instruction names. 3D Diffuser Actor cross-attends its visual tokens to the instruction before the
  // denoising; here the instruction reached only the action query (context tokens, or model.language_film's
  // one scale and shift of the CNN), and the episode's first keyframe, the one that must find the
  // object, stayed 5-9 cm off on the 18 tasks (rounds 22-23). Our choice of where: on the 8-px tokens,
  // a quarter of the anchors' cost
  int scene_language_layers = 0;
  // Whether the readout reads what it chose: the attention-weighted mean of the anchors' features is
  // added (through a linear layer) to the query before the offset, rotation and gripper heads, so
  // that the rotation can follow the chosen surface (which way the chest faces) rather than be
  // inferred from the query's own attention
  bool anchor_features = true;
  // The anchored readout's window (normalised units; 0.1 = 5 cm; 0 = off): the position and the read
  // features are the attention-weighted mean over the anchors within this distance of the most attended
  // one, not over all of them. A softmax spread over two handles, or over a whole chest, averages to a
  // point between them that is no anchor at all; within the window the mean stays on one surface
  double anchor_window = 0.0;
  // Whether only the scene points inside the normalisation workspace (|x| <= 1 on every axis) are
  // anchors. Pixels that hit nothing or lie far off are clamped to +-3 units; a softmax that puts a
  // little weight on such points can reach any position, which stays where it is when the scene moves
  bool anchors_in_workspace = false;
  // Votes (0 = off; else the width of each vote's hidden layer): every anchor proposes its own point,
  // its position plus offset_scale tanh(vote(anchor feature, query)), and the position is the
  // attention-weighted mean of the proposals, in place of the mean of the anchors' positions plus one
  // offset. A spread softmax then averages proposals that agree, where the plain mean averages the
  // anchors themselves, which pulls the point towards the middle of what was attended (round 3: the
  // approach keyframe's lateral error is the training positions' mean, the bottom drawer's height the
  // table's)
  int anchor_votes = 0;
  // The predicted position clamped into the box the training keyframes span, grown by clamp_margin_m
  // (m) on every side, as 3D Diffuser Actor clamps into its tasks' keypose bounds: a learned press or
  // pull a little past every demo's is then a move to the box's edge, not a position outside the
  // scene bound that ends the episode as invalid_action (our choice; off = the prediction as it is)
  bool clamp_position = false;
  double clamp_margin_m = 0.01;
  // That box (m, world frame, 3 numbers each): train writes its samples' keyframe positions' bounds
  // where these are empty and keeps them where the config gives them. Empty = not known (a checkpoint
  // from before the setting), which clamp_position refuses
  std::vector<double> position_lo, position_hi;
};

struct TudpConfig {
  double sigma = 0.5;           // noise of the training actions, y = y_hat + sigma n
  double velocity_limit = 0.5;  // v of the conditional field
  double radius = 0.1;          // l, the neighbourhood of a successful action
  double m = -20.0;             // the score label's slope (the paper: m < -10)
  double delta = 0.01;          // early termination threshold
  double w_open = 0.4;          // weight of the gripper (and collision) BCE terms
  // the norm in L_noise = E||eps_theta - lambda eps(y|y_hat)||: "norm", the paper's (a median field),
  // or "squared" (a mean field, in which the other modes' bias that lambda removes is plainest; the toy
  // tests use it). On 10 demos of open_drawer, 1,000 steps, the norm ended TUDP's keyframes 1.0 cm off
  // (median), where squared stayed at several cm: squared lets the far samples, whose targets are large,
  // outweigh the near ones that place the action. Or "l1", the sum of the components' absolute errors
  // (the baseline's loss form): each component keeps its own gradient, where the norm's gradient
  // e / |e| gives the position's components a share as small as their part of the error
  std::string noise_loss = "norm";
  // The weight of the position's three dimensions in L_noise's norm (1 = the paper's one norm over
  // all nine). 1 cm is 0.02 normalised units while a 10-degree rotation error is about 0.25 in the 6-D
  // rotation, so with one norm the rotation decides the gradient; the baseline weights its position
  // and rotation L1 terms 30 : 10
  double position_weight = 1.0;
  // With field_output "target": the weight of a direct loss on the point D(x, y) the field leads to,
  // the L1 distance of D from the label with the position weighted 3 : 1 (the baseline's 30 : 10), on
  // every phase-2 sample (0 = off, the paper's loss alone). The velocity-limited target fixes only
  // the direction of y - D for samples further than v from the label, so D itself is learned from the
  // near samples alone; the baseline's sample prediction is supervised from every noise level
  double target_loss = 0.0;
  // the score branch's loss against its soft label: "l1" (the paper's E|s - s_hat|) or "bce". L1 on a
  // sigmoid stops learning once the sigmoid saturates, and where almost every label is 0 it does:
  // on the toy problem the branch collapsed to 0 at two of three successful actions. BCE with soft
  // labels keeps its gradient (s - s_hat) and learned them all.
  std::string score_loss = "bce";
  // What the unified branch's last layer gives: "target", a point D(x, y) that the field leads to,
  // with eps_theta = v (y - D) / max(v, ||y - D||) (y - D without the velocity limit), or "direct",
  // eps_theta itself. Every target of L_noise (lambda eps(y | y_hat), lambda in [0, 2)) lies in the
  // ball of radius v that "target" spans, and a single successful action needs only D = y_hat,
  // constant in y. "direct" must bend its output at |y - y_hat| = v around a y_hat it infers from
  // the observation: on 10 demos of open_drawer (400 steps) it learned an almost linear field whose
  // slope next to y_hat was 0.4 instead of 1, which left the fixed point of the iteration 3 cm from
  // the label (median keyframe error 4-6 cm); "target" had a slope of 0.95, a fixed point 1 cm away
  // and 1.2-1.3 cm median error (our choice; the paper does not describe its output layer)
  std::string field_output = "target";
  // N at inference. y_0 ~ N(0, I) in 9-D starts about 3.3 from the label (sqrt(9 + |y_hat|^2), the
  // 6-D rotation alone has norm sqrt(2)), and each step is at most v = 0.5 long, so 7 steps are
  // needed before the last one lands: at N = 5 TUDP stopped 17 cm from the label (median, 10
  // open_drawer demos), at N = 10 it stopped early at 8-9 iterations, 0.4-1 cm from it
  int iterations = 10;
  bool action_wise = true;         // false: no phase 1, lambda = 1 (ablation)
  bool velocity_limited = true;    // false: eps = y - y_hat (ablation)
  bool early_termination = true;   // false: always N iterations (ablation)
  double phase1_fraction = 0.3;    // of the training steps spent on the discrimination branch
  bool finetune_encoder = true;    // phase 2 trains the encoder too (else it is frozen after phase 1)
  int noisy_per_observation = 16;  // M: noisy actions per encoded observation per step
  // Of phase 1's training noise, this fraction is drawn near the label instead of at sigma: at
  // l sqrt(2 / D) per axis, so |y - y_hat| is about l sqrt(2) in any dimension D (l per axis in the 2-D
  // toy). With sigma alone almost no sample lands within l of its label (2 % in 2-D, none in 9-D), and
  // the score branch never learns where a successful action is; a per-axis scale of l, used before,
  // put the 9-D samples at about 3l, outside too (our choice; the paper is silent; 0 restores the
  // plain sampling).
  double near_fraction = 0.25;
  // The same for phase 2 (and for the ablation without phase 1). At sigma alone, in 9-D,
  // |y - y_hat| is about 1.5: the velocity-limited target is then a unit direction almost everywhere
  // and the head never sees the field where the last iteration needs it, next to y_hat. On 10 demos
  // of open_drawer (1,000 steps, norm loss, direct output), a quarter at 3l left TUDP's keyframes
  // several cm off; half at l sqrt(2) brought them to 1.0 cm, with M = 16. With the target output
  // (400 steps, two seeds): none 1.5 / 2.2 cm, a quarter 0.9 / 0.8 cm, half 0.6 / 1.0 cm
  double field_near_fraction = 0.5;
  bool init_normal = true;  // y_0 ~ N(0, I) in the normalised space (else uniform in [-1, 1])
  // Of phase 2's samples, this fraction (the last of each row) is drawn from the inference start
  // distribution itself (y_0 above, independent of the label), about 3.3 from the label in 9-D, where
  // the sigma samples (about 1.5 away) never reach: the first iterations run where the field was
  // trained (our choice; 0 = the paper's sampling)
  double start_fraction = 0.0;
  // Of phase 2's samples, this fraction is drawn near another row's label (a random pairing of the
  // batch's rows, at the near scale), with this row's label as the target. Near samples alone teach
  // the field that an action next to a handle belongs to that handle, which holds in training and
  // needs neither the instruction nor the observation; from another sample's action (the wrong
  // drawer's handle, another keyframe) only they tell where to go. On open_drawer (10 scenes x 5
  // approaches) the first keyframe, where the instruction alone picks the drawer, was the error:
  // 3-10 cm at heights between two handles, where every later keyframe was within 1-3 cm. A quarter
  // (round 17's E55, six seeds) changed neither that nor success (our choice; 0 = the paper's
  // sampling)
  double field_other_fraction = 0.0;
  // Inference keeps each iterate in the normalisation box [-1, 1] (the model's workspace, PerAct's
  // scene bound), as the baseline clips its predicted x0 at every step (and 3D Diffuser Actor its
  // positions to the keypose bounds). Without it a field that leads past the scene (anchors on the
  // background lie up to 3 units out) gives a position outside the workspace, which ends the episode
  // on invalid_action (our choice; the paper is silent)
  bool clip_sample = false;
  // Phase 2 keeps training the score branch (L_score added, on phase 1's sampling) while lambda is
  // read from it. The paper freezes it; with finetune_encoder its input drifts under it: on E38's
  // open_drawer checkpoint s(x, y) was 0.03-0.12 over the whole plane through the label (tudp-bench
  // field), so lambda was 0.9-1.1 where it should be 2 at the label (our choice; off = the paper's)
  bool score_in_phase2 = false;
  // How an inference iteration moves (field_output "target"): "target", y_{t+1} = D(x, y_t), the
  // point the field leads to, at once; or "field", the paper's y_{t+1} = y_t - eps(x, y_t), at most v
  // per step, so from y_0 about 3.3 away at least 7 steps are needed. On open_drawer (E39, three
  // seeds, results/learning round 10) the paper's step ended 0 / 0 / 9 / 83 % of test episodes at
  // N = 1, 2, 5, 10, the step to D 67 / 86 / 87 / 87 %, on val 85 % (field) and 88 % (target) at
  // N = 10 (our choice; "field" = the paper's; checkpoints from before the setting keep "field")
  TudpStep step = TudpStep::kTarget;
};

struct DdpmConfig {
  int train_timesteps = 100;
  int inference_steps = 100;  // K: 100 is full DDPM, fewer uses DDIM on a sub-sequence
  double position_weight = 30.0;
  double rotation_weight = 10.0;
  double w_open = 0.4;
  int noisy_per_observation = 8;
  // what the network predicts: "epsilon" (the noise, 3D Diffuser Actor's choice) or "sample" (x0,
  // from which the noise is derived, eps = (x_t - sqrt(abar) x0) / sqrt(1 - abar)); the L1 loss is on
  // what is predicted. model.position_readout anchored needs "sample": an anchor is a point, not noise
  std::string prediction = "sample";
};

struct TrainConfig {
  Method method = Method::kTudp;
  int steps = 2000;
  int batch = 32;
  double lr = 1e-4;
  double weight_decay = 1e-4;
  // the learning rate: a linear warm-up over warmup_steps, then "cosine" decay to lr_floor * lr, or
  // "constant". With per_phase (TUDP), each phase runs its own warm-up and decay, so phase 2's fresh
  // field branch does not start at a rate already decayed by phase 1
  int warmup_steps = 0;
  std::string schedule = "cosine";
  double lr_floor = 0.0;
  bool per_phase = false;
  // augmentation: each step shifts every sample's scene, past poses and target by one random offset,
  // uniform in +-shift_m on x and y (metres), and turns them about the vertical axis through the robot's
  // base by up to +-yaw_deg (the images' colours stay; the points move). 0 = off
  double shift_m = 0.0;
  double yaw_deg = 0.0;
  // augmentation of the task's objects alone: each step turns the objects' points of every sample at
  // an episode's start (before its first keyframe, the arm at its start pose) about the vertical
  // through their centroid by up to +-object_yaw_deg and shifts them by up to +-object_shift_m on x
  // and y, the target (and its focus) with them; the robot's, the table's and the floor's points and
  // the start pose stay, and so do the images' colours. Where the whole scene turns (yaw_deg), the
  // objects keep their pose relative to the robot; this draws new ones, which 10 demos cover sparsely
  // (on open_drawer's 10 scenes, two of them turned to +yaw, and the rollouts of such scenes failed
  // most: results/learning round 15). Needs the samples' object masks (eval::SampleOptions); later
  // samples are left alone because the arm stands among the objects there (our choice; 0 = off)
  double object_yaw_deg = 0.0;
  double object_shift_m = 0.0;
  bool turns_objects() const { return object_yaw_deg > 0 || object_shift_m > 0; }
  // augmentation of proprioception: each step moves every past pose's position (the current one
  // included) by its own offset, uniform in +-history_noise_m on each axis (metres); the images and
  // the target stay. A policy that places its next action from where the hand is (a fixed offset from
  // its last pose) is then off by that noise, and one that places it from the scene is not: in a
  // rollout the hand is where the policy's own last action put it, not where a demo's was (our
  // choice; 0 = off)
  double history_noise_m = 0.0;
  // each step draws each sample's instruction among its episode's paraphrases (else the one fixed when
  // the dataset was read)
  bool paraphrases = false;
  // How often a batch draws a sample at an episode's start (the arm at its start pose, the target
  // the first keyframe), relative to any other sample (1 = uniform over samples). The first keyframe
  // is where the policy must find the named object from the scene alone (every later one starts next
  // to it, from the hand's pose): on 50 scenes per task it stayed 4-13 cm off on the training
  // samples themselves after 10,000 steps where every later keyframe was within 1-2 cm (round 23),
  // and it is one sample in six or seven (our choice)
  double start_weight = 1.0;
  // The exponential moving average of the weights that checkpoints, probes and inference use (0 = off,
  // the weights of the last step): after each step avg = d avg + (1 - d) w, with d = min(ema,
  // (1 + k) / (10 + k)) at step k, so that the first steps do not keep the initial weights. Diffusion
  // Policy and DDPM evaluate such an average; the training weights are kept beside it for a resume
  double ema = 0.0;
  int checkpoint_every = 500;
  int log_every = 10;
  // every this many steps (and at the end) training predicts its validation samples and up to
  // probe_samples of its training samples and writes their keyframe errors (probe.csv, curve.csv);
  // 0 = never
  int probe_every = 0;
  int probe_samples = 128;
  std::uint64_t seed = 0;
  int threads = 0;              // torch intra-op threads; 0 = the core count
  std::string device = "auto";  // auto (CUDA when available), cpu, cuda
};

struct PolicyConfig {
  ModelConfig model;
  TudpConfig tudp;
  DdpmConfig ddpm;
  TrainConfig train;
};

nlohmann::json to_json(const PolicyConfig& c);
// Fields missing from `j` keep their defaults; unknown fields and bad values throw InputError naming
// `source` and the field.
PolicyConfig config_from_json(const nlohmann::json& j, const std::string& source);
// A YAML file over the defaults (same schema as to_json). Throws InputError naming the file.
PolicyConfig load_config_file(const std::filesystem::path& path);
// YAML text as JSON, scalars typed as YAML reads them (true/false, integers, reals, else strings).
// Throws InputError "<source> is not valid YAML: ..." when it does not parse.
nlohmann::json yaml_text_to_json(const std::string& text, const std::string& source);

// Checks ranges (positive sizes, method name, ...); throws InputError naming `source`.
void validate(const PolicyConfig& c, const std::string& source);

}  // namespace tudp::policy
