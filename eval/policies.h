// Every policy eval can run, behind one registry (README, "Adding a policy").
//
// A policy plays one episode: eval calls begin() once after the scene is reset, then act() once per
// keyframe step until the policy returns nothing, the task succeeds or the step limit is reached.
// A policy that names cameras gets each step's rendered observation; one that names none (the
// scripted expert, random poses) gets none and costs no rendering. Every policy may read the task's
// environment, which only the scripted expert does (it is privileged: it plays the task's script).
//
// The registry maps a name ("oracle", "random", or one added by register_policy) to a factory;
// anything else given as --policy is a checkpoint file, loaded by policy::load_policy, whose method
// ("tudp" or "ddpm") is registered too, for its display name; several checkpoint files separated by
// commas are an ensemble of them (policy/ensemble.h), whose records name the members' method.
// Records keep the policy's method name; reports show a registered method by its display name and
// any other by the name itself.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "policy/ensemble.h"
#include "policy/policy.h"
#include "sim/action.h"
#include "sim/executor.h"
#include "sim/rng.h"

namespace tudp::tasks {
class TaskEnv;
}

namespace tudp::eval {

// what act() is given: the environment (privileged), the observation (null when the policy names no
// cameras), the step's seed and its index
struct PolicyStep {
  tasks::TaskEnv& env;
  const policy::Observation* observation = nullptr;
  Seed seed;
  int step = 0;
};

struct PolicyAction {
  sim::Action action;
  sim::MoveOptions move;
  // the move is the script's own (the scripted expert's Cartesian lines), which eval's path rule
  // leaves as it is (EvalOptions::path)
  bool scripted_move = false;
  // what the record keeps instead of `action`, when set: the learned policy's own prediction while the
  // expert's action is executed (follow_expert)
  int iterations = 0;  // denoising iterations (0 for a policy that does not denoise)
  double inference_ms = 0;
  std::optional<sim::Action> recorded;
};

class EvalPolicy {
 public:
  virtual ~EvalPolicy() = default;
  // the method its records name (a registered name, or a checkpoint's method)
  virtual std::string method() const = 0;
  // the cameras it observes at image_size() (none: nothing is rendered)
  virtual std::vector<std::string> cameras() const { return {}; }
  virtual int image_size() const { return 0; }
  // once per episode, after the scene is reset; `seed` is the episode's, `repeat` its repeat
  virtual void begin(tasks::TaskEnv& env, Seed seed, int repeat) {
    (void)env;
    (void)seed;
    (void)repeat;
  }
  // the next action, or nothing when the policy has no more to do
  virtual std::optional<PolicyAction> act(const PolicyStep& step) = 0;
  // after its last action, whether physics may run on (up to 1 s) until the task's condition holds:
  // the scripted expert's last waypoint can leave an object in motion
  virtual bool settles() const { return false; }
};

// what eval passes a factory: the --policy value and the options that apply to learned policies
struct PolicySpec {
  std::string policy;
  int iterations = 0;                         // > 0 overrides a checkpoint's N or K
  bool early_termination = true;              // TUDP only
  std::optional<policy::TudpStep> tudp_step;  // TUDP only: policy::LoadOptions::tudp_step
  std::optional<double> anchor_window;        // policy::LoadOptions::anchor_window
  std::optional<bool> clamp_position;         // policy::LoadOptions::clamp_position
  int candidates = 1;                         // policy::LoadOptions::candidates
  policy::EnsembleChoice ensemble_choice = policy::EnsembleChoice::kMedoid;  // an ensemble's choice
  std::optional<policy::Method> method;  // a checkpoint of another method is refused (none = any)
};

struct PolicyInfo {
  std::string name;         // what --policy and records use: lower case letters, digits and '_'
  std::string display;      // the row's name in reports ("TUDP", "Oracle")
  std::string description;  // one line for --help and README
  bool reference = false;   // a reference row of every table (oracle and random), not a method compared
  bool checkpoint = false;  // made from a checkpoint file of this method, not by name
};

using PolicyFactory = std::function<std::unique_ptr<EvalPolicy>(const PolicySpec&)>;

// Adds a policy. Throws InputError for a name that is taken or not of the allowed form. The builtin
// policies (tudp, ddpm, oracle, random) are registered before any call returns.
void register_policy(const PolicyInfo& info, PolicyFactory make = {});

// the registered policy of this name, or null
const PolicyInfo* find_policy(const std::string& name);
std::vector<PolicyInfo> registered_policies();
// whether a name is a registered checkpoint method (tudp, ddpm): trained by a plan, not made by name
bool is_checkpoint_method(const std::string& name);
// the names --policy accepts besides a checkpoint file
std::vector<std::string> named_policies();

// A registered policy by name, or the checkpoint file spec.policy names. Throws InputError naming the
// value for a checkpoint that cannot be loaded.
std::unique_ptr<EvalPolicy> make_policy(const PolicySpec& spec);

// `policy` predicting at every step while the scripted expert acts (teacher forcing): each step's
// record is the policy's prediction, the motion the expert's, so that `versus-expert` reads the
// policy's error on the expert's own states, apart from its compounding errors. The policy's method.
std::unique_ptr<EvalPolicy> following_the_expert(std::unique_ptr<EvalPolicy> policy);

// what reports call a method (a registered one's display name, else the name)
std::string display_name(const std::string& method);
// whether a method is a reference row (oracle, random, or one registered as such)
bool is_reference_method(const std::string& method);
// whether a name can be a method in a record: kMethodNameRule
bool valid_method_name(const std::string& name);
inline constexpr const char* kMethodNameRule = "lower case letters, digits and '_', starting with a letter";

}  // namespace tudp::eval
