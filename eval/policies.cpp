#include "eval/policies.h"

#include <algorithm>
#include <mutex>

#include "policy/ensemble.h"
#include "sim/error.h"
#include "tasks/env.h"
#include "tasks/task.h"

namespace tudp::eval {

namespace {

// the scripted expert on the episode's own scene: the task's waypoints, one per step, each moved as
// the script says (its Cartesian lines: MoveOptions::linear, the pulls and pushes); or, planned, the
// same poses moved to as a policy's actions are (eval's path rule): what a keyframe policy that
// predicts the expert's poses exactly achieves under the protocol's execution
class OraclePolicy final : public EvalPolicy {
 public:
  explicit OraclePolicy(bool planned = false) : planned_(planned) {}
  std::string method() const override { return planned_ ? "oracle_planned" : "oracle"; }
  void begin(tasks::TaskEnv& env, Seed, int) override {
    script_ = env.task().waypoints(env.world(), env.scene());
  }
  std::optional<PolicyAction> act(const PolicyStep& s) override {
    if (s.step >= static_cast<int>(script_.size())) return std::nullopt;
    const tasks::Waypoint& w = script_[static_cast<size_t>(s.step)];
    PolicyAction a;
    a.action = sim::Action::from_pose(w.refine ? w.refine(s.env.world()) : w.X_WT, w.gripper_open,
                                      w.ignore_collisions);
    a.move.linear = w.linear && !planned_;
    a.scripted_move = !planned_;
    return a;
  }
  bool settles() const override { return true; }

 private:
  bool planned_;
  std::vector<tasks::Waypoint> script_;
};

// random poses: a position in the workspace, a uniformly random orientation, random bits
class RandomPolicy final : public EvalPolicy {
 public:
  std::string method() const override { return "random"; }
  void begin(tasks::TaskEnv&, Seed seed, int repeat) override {
    rng_ = Rng(seed_hash(seed, "random policy", {static_cast<std::uint64_t>(repeat)}));
  }
  std::optional<PolicyAction> act(const PolicyStep& s) override {
    const sim::Workspace& w = s.env.config().motion.workspace;
    PolicyAction a;
    for (int i = 0; i < 3; ++i) a.action.position[i] = rng_.uniform(w.lo[i], w.hi[i]);
    const sim::Quat q(rng_.normal(), rng_.normal(), rng_.normal(), rng_.normal());
    a.action.quat_xyzw = sim::quat_to_xyzw(q.normalized());
    a.action.gripper_open = rng_.uniform() < 0.5 ? 1.0 : 0.0;
    a.action.ignore_collisions = rng_.uniform() < 0.5 ? 1.0 : 0.0;
    return a;
  }

 private:
  Rng rng_{Seed{0}};
};

// a learned policy (policy/policy.h) from its checkpoint: it sees the rendered observation only
class LearnedPolicy final : public EvalPolicy {
 public:
  explicit LearnedPolicy(std::unique_ptr<policy::Policy> p) : p_(std::move(p)) {}
  std::string method() const override { return p_->name(); }
  std::vector<std::string> cameras() const override { return p_->cameras(); }
  int image_size() const override { return p_->image_size(); }
  std::optional<PolicyAction> act(const PolicyStep& s) override {
    if (!s.observation) throw std::logic_error("a learned policy stepped without an observation");
    const policy::PolicyOutput out = p_->act(*s.observation, s.seed);
    PolicyAction a;
    a.action = out.action;
    a.iterations = out.iterations;
    a.inference_ms = out.inference_ms;
    return a;
  }

 private:
  std::unique_ptr<policy::Policy> p_;
};

struct Entry {
  PolicyInfo info;
  PolicyFactory make;
};

struct Registry {
  std::mutex mutex;
  std::vector<Entry> entries;  // in registration order: the builtins first
};

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    reg->entries.push_back(
        {{"tudp", "TUDP", "a TUDP checkpoint (tudp-bench train --method tudp)", false, true}, {}});
    reg->entries.push_back(
        {{"ddpm", "DDPM", "a baseline checkpoint (tudp-bench train --method ddpm)", false, true}, {}});
    reg->entries.push_back({{"oracle", "Oracle", "the scripted expert on each test scene", true, false},
                            [](const PolicySpec&) { return std::make_unique<OraclePolicy>(); }});
    reg->entries.push_back(
        {{"oracle_planned", "Oracle (planned)",
          "the scripted expert's poses moved to as a policy's actions are (eval's --path rule, not "
          "the script's own moves)",
          true, false},
         [](const PolicySpec&) { return std::make_unique<OraclePolicy>(true); }});
    reg->entries.push_back(
        {{"random", "Random", "random workspace poses, orientations and gripper bits", true, false},
         [](const PolicySpec&) { return std::make_unique<RandomPolicy>(); }});
    return reg;
  }();
  return *r;
}

const Entry* find_entry(Registry& r, const std::string& name) {
  for (const Entry& e : r.entries)
    if (e.info.name == name) return &e;
  return nullptr;
}

class FollowingTheExpert final : public EvalPolicy {
 public:
  explicit FollowingTheExpert(std::unique_ptr<EvalPolicy> policy)
      : policy_(std::move(policy)), expert_(std::make_unique<OraclePolicy>()) {}
  std::string method() const override { return policy_->method(); }
  std::vector<std::string> cameras() const override { return policy_->cameras(); }
  int image_size() const override { return policy_->image_size(); }
  void begin(tasks::TaskEnv& env, Seed seed, int repeat) override {
    policy_->begin(env, seed, repeat);
    expert_->begin(env, seed, repeat);
  }
  std::optional<PolicyAction> act(const PolicyStep& step) override {
    const std::optional<PolicyAction> mine = policy_->act(step);
    std::optional<PolicyAction> theirs = expert_->act(step);
    if (!mine || !theirs) return std::nullopt;
    theirs->recorded = mine->action;
    theirs->iterations = mine->iterations;
    theirs->inference_ms = mine->inference_ms;
    return theirs;
  }
  bool settles() const override { return expert_->settles(); }

 private:
  std::unique_ptr<EvalPolicy> policy_, expert_;
};

}  // namespace

bool valid_method_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] < 'a' || name[0] > 'z') return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

void register_policy(const PolicyInfo& info, PolicyFactory make) {
  if (!valid_method_name(info.name)) {
    throw InputError("policy name '" + info.name + "': expected " + kMethodNameRule);
  }
  if (!info.checkpoint && !make)
    throw InputError("policy '" + info.name + "' is registered without a factory");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (find_entry(r, info.name)) throw InputError("policy '" + info.name + "' is already registered");
  r.entries.push_back({info, std::move(make)});
}

const PolicyInfo* find_policy(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const Entry* e = find_entry(r, name);
  return e ? &e->info : nullptr;
}

std::vector<PolicyInfo> registered_policies() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<PolicyInfo> out;
  for (const Entry& e : r.entries) out.push_back(e.info);
  return out;
}

bool is_checkpoint_method(const std::string& name) {
  const PolicyInfo* p = find_policy(name);
  return p && p->checkpoint;
}

std::vector<std::string> named_policies() {
  std::vector<std::string> out;
  for (const PolicyInfo& p : registered_policies())
    if (!p.checkpoint) out.push_back(p.name);
  return out;
}

std::unique_ptr<EvalPolicy> make_policy(const PolicySpec& spec) {
  PolicyFactory make;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const Entry* e = find_entry(r, spec.policy);
    if (e && !e->info.checkpoint) make = e->make;
  }
  if (make) return make(spec);
  policy::LoadOptions lo;
  lo.iterations = spec.iterations;
  lo.early_termination = spec.early_termination;
  lo.tudp_step = spec.tudp_step;
  lo.anchor_window = spec.anchor_window;
  lo.clamp_position = spec.clamp_position;
  lo.candidates = spec.candidates;
  lo.method = spec.method;
  const std::vector<std::filesystem::path> checkpoints = policy::split_checkpoints(spec.policy);
  if (checkpoints.size() > 1)
    return std::make_unique<LearnedPolicy>(policy::load_ensemble(checkpoints, lo, spec.ensemble_choice));
  if (spec.ensemble_choice != policy::EnsembleChoice::kMedoid)
    throw InputError(
        std::string("the ensemble choice ") + policy::to_string(spec.ensemble_choice) +
        " needs an ensemble (three or more checkpoints separated by commas), got one: " + spec.policy);
  return std::make_unique<LearnedPolicy>(policy::load_policy(spec.policy, lo));
}

std::string display_name(const std::string& method) {
  const PolicyInfo* p = find_policy(method);
  return p ? p->display : method;
}

bool is_reference_method(const std::string& method) {
  const PolicyInfo* p = find_policy(method);
  return p && p->reference;
}

std::unique_ptr<EvalPolicy> following_the_expert(std::unique_ptr<EvalPolicy> policy) {
  return std::make_unique<FollowingTheExpert>(std::move(policy));
}

}  // namespace tudp::eval
