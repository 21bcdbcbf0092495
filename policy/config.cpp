#include "policy/config.h"

#include <yaml-cpp/yaml.h>

#include <concepts>
#include <functional>
#include <limits>
#include <optional>
#include <regex>
#include <type_traits>

#include "sim/error.h"

namespace tudp::policy {
namespace {

using nlohmann::json;

json vec3(const sim::Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// A plain (unquoted, untagged) YAML scalar typed as YAML 1.2's core schema types it: null (~, null,
// empty), a boolean, an integer (decimal, 0x hex, 0o octal), a float (.5, 1e3, .inf, -.inf, .nan),
// else a string
json plain_scalar(const std::string& s) {
  static const std::regex null_re("~|null|Null|NULL|");
  static const std::regex true_re("true|True|TRUE"), false_re("false|False|FALSE");
  static const std::regex int_re("[-+]?[0-9]+"), hex_re("0x[0-9a-fA-F]+"), oct_re("0o[0-7]+");
  static const std::regex float_re("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  static const std::regex inf_re("[-+]?\\.(inf|Inf|INF)"), nan_re("\\.(nan|NaN|NAN)");
  if (std::regex_match(s, null_re)) return nullptr;
  if (std::regex_match(s, true_re)) return true;
  if (std::regex_match(s, false_re)) return false;
  // an integer beyond 64 bits: a decimal one as the nearest real, a hex or octal one as infinity
  if (std::regex_match(s, int_re)) {
    try {
      return std::stoll(s);
    } catch (const std::out_of_range&) {
      return std::stod(s);
    }
  }
  const bool hex = std::regex_match(s, hex_re);
  if (hex || std::regex_match(s, oct_re)) {
    try {
      return std::stoll(s.substr(2), nullptr, hex ? 16 : 8);
    } catch (const std::out_of_range&) {
      return std::numeric_limits<double>::infinity();
    }
  }
  if (std::regex_match(s, float_re)) return std::stod(s);
  if (std::regex_match(s, inf_re))
    return s[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  if (std::regex_match(s, nan_re)) return std::numeric_limits<double>::quiet_NaN();
  return s;
}

// YAML to JSON, scalars typed as YAML types them: a quoted or !!str-tagged scalar is a string, a
// plain one is typed by plain_scalar
json yaml_to_json(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      json j = json::object();
      for (const auto& kv : n) j[kv.first.as<std::string>()] = yaml_to_json(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      json j = json::array();
      for (const auto& e : n) j.push_back(yaml_to_json(e));
      return j;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = n.as<std::string>();
      // "!" is yaml-cpp's tag of a quoted scalar, "?" that of a plain one
      if (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str") return s;
      return plain_scalar(s);
    }
    default:
      return nullptr;  // ~, null and an empty value
  }
}

// overlays the fields of `j` on `target`, refusing names the defaults do not have
void overlay(json& target, const json& j, const std::string& source, const std::string& path) {
  if (!j.is_object()) throw InputError(source + ": '" + path + "' must be a mapping");
  for (const auto& [k, v] : j.items()) {
    const std::string here = path.empty() ? k : path + "." + k;
    if (!target.contains(k)) throw InputError(source + ": unknown setting '" + here + "'");
    if (target[k].is_object()) {
      overlay(target[k], v, source, here);
    } else {
      const bool numeric_ok = target[k].is_number() && v.is_number();
      if (target[k].type() != v.type() && !numeric_ok) {
        throw InputError(source + ": setting '" + here + "' has the wrong type (expected " +
                         std::string(target[k].type_name()) + ")");
      }
      target[k] = v;
    }
  }
}

// Each section's fields, named once: the visitor f(key, field) sees every field of s (const or not)
// in the order config.json lists them.
template <class S, class F>
requires std::same_as<std::remove_const_t<S>, ModelConfig>
void each_field(S& m, F&& f) {
  f("cameras", m.cameras);
  f("image_size", m.image_size);
  f("encoder_size", m.encoder_size);
  f("width", m.width);
  f("heads", m.heads);
  f("cross_layers", m.cross_layers);
  f("ffn_mult", m.ffn_mult);
  f("history", m.history);
  f("max_words", m.max_words);
  f("workspace_lo", m.workspace_lo);
  f("workspace_hi", m.workspace_hi);
  f("position_readout", m.position_readout);
  f("equivariant", m.equivariant);
  f("offset_scale", m.offset_scale);
  f("anchor_loss", m.anchor_loss);
  f("anchor_tau", m.anchor_tau);
  f("anchor_target", m.anchor_target);
  f("rotary_wavelengths", m.rotary_wavelengths);
  f("anchor_stride", m.anchor_stride);
  f("geometry", m.geometry);
  f("history_anchors", m.history_anchors);
  f("history_order", m.history_order);
  f("language_film", m.language_film);
  f("context_first", m.context_first);
  f("scene_language_layers", m.scene_language_layers);
  f("anchor_features", m.anchor_features);
  f("anchor_window", m.anchor_window);
  f("anchor_votes", m.anchor_votes);
  f("anchors_in_workspace", m.anchors_in_workspace);
  f("clamp_position", m.clamp_position);
  f("clamp_margin_m", m.clamp_margin_m);
  f("position_lo", m.position_lo);
  f("position_hi", m.position_hi);
}

template <class S, class F>
requires std::same_as<std::remove_const_t<S>, TudpConfig>
void each_field(S& t, F&& f) {
  f("sigma", t.sigma);
  f("velocity_limit", t.velocity_limit);
  f("radius", t.radius);
  f("m", t.m);
  f("delta", t.delta);
  f("w_open", t.w_open);
  f("noise_loss", t.noise_loss);
  f("position_weight", t.position_weight);
  f("target_loss", t.target_loss);
  f("score_loss", t.score_loss);
  f("field_output", t.field_output);
  f("iterations", t.iterations);
  f("action_wise", t.action_wise);
  f("velocity_limited", t.velocity_limited);
  f("early_termination", t.early_termination);
  f("phase1_fraction", t.phase1_fraction);
  f("finetune_encoder", t.finetune_encoder);
  f("noisy_per_observation", t.noisy_per_observation);
  f("near_fraction", t.near_fraction);
  f("field_near_fraction", t.field_near_fraction);
  f("init_normal", t.init_normal);
  f("start_fraction", t.start_fraction);
  f("field_other_fraction", t.field_other_fraction);
  f("clip_sample", t.clip_sample);
  f("score_in_phase2", t.score_in_phase2);
  f("step", t.step);
}

template <class S, class F>
requires std::same_as<std::remove_const_t<S>, DdpmConfig>
void each_field(S& d, F&& f) {
  f("train_timesteps", d.train_timesteps);
  f("inference_steps", d.inference_steps);
  f("position_weight", d.position_weight);
  f("rotation_weight", d.rotation_weight);
  f("w_open", d.w_open);
  f("noisy_per_observation", d.noisy_per_observation);
  f("prediction", d.prediction);
}

template <class S, class F>
requires std::same_as<std::remove_const_t<S>, TrainConfig>
void each_field(S& t, F&& f) {
  f("method", t.method);
  f("steps", t.steps);
  f("batch", t.batch);
  f("lr", t.lr);
  f("weight_decay", t.weight_decay);
  f("warmup_steps", t.warmup_steps);
  f("schedule", t.schedule);
  f("lr_floor", t.lr_floor);
  f("per_phase", t.per_phase);
  f("shift_m", t.shift_m);
  f("yaw_deg", t.yaw_deg);
  f("object_yaw_deg", t.object_yaw_deg);
  f("object_shift_m", t.object_shift_m);
  f("history_noise_m", t.history_noise_m);
  f("paraphrases", t.paraphrases);
  f("start_weight", t.start_weight);
  f("ema", t.ema);
  f("checkpoint_every", t.checkpoint_every);
  f("log_every", t.log_every);
  f("probe_every", t.probe_every);
  f("probe_samples", t.probe_samples);
  f("seed", t.seed);
  f("threads", t.threads);
  f("device", t.device);
}

// the sections, in config.json's order
template <class P, class F>
void each_section(P& c, F&& f) {
  f("model", c.model);
  f("tudp", c.tudp);
  f("ddpm", c.ddpm);
  f("train", c.train);
}

json field_json(const sim::Vec3& v) {
  return vec3(v);
}
template <class E>
requires std::is_enum_v<E> json field_json(const E& v) {
  return json(name_in(names(v), v));
}
template <class T>
json field_json(const T& v) {
  return json(v);
}

// j as T, or an InputError naming the field and what it holds (a list of numbers with a string in it
// passes the overlay's type check, which compares the list, not its items: the fuzzer found it)
template <class T>
T field_value(const json& j, const std::string& where) {
  try {
    return j.get<T>();
  } catch (const json::exception&) {
    throw InputError(where +
                     " has the wrong type: " + j.dump(-1, ' ', false, json::error_handler_t::replace));
  }
}

void read_field(const json& j, sim::Vec3& v, const std::string& where) {
  const auto n = field_value<std::vector<double>>(j, where);
  if (n.size() != 3) throw InputError(where + " needs 3 numbers");
  v = sim::Vec3(n[0], n[1], n[2]);
}
// an enum by its name (policy/methods.h), or InputError "<where> must be one of a, b, not 'c'"
template <class E>
requires std::is_enum_v<E>
void read_field(const json& j, E& v, const std::string& where) {
  const auto name = field_value<std::string>(j, where);
  const std::optional<E> found = find_name(names(v), name);
  if (!found) throw InputError(where + " must be one of " + names_of(names(v)) + ", not '" + name + "'");
  v = *found;
}
template <class T>
void read_field(const json& j, T& v, const std::string& where) {
  v = field_value<T>(j, where);
}

}  // namespace

nlohmann::json yaml_text_to_json(const std::string& text, const std::string& source) {
  try {
    return yaml_to_json(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw InputError(source + " is not valid YAML: " + e.what());
  }
}

json to_json(const PolicyConfig& c) {
  json out = json::object();
  each_section(c, [&](const char* name, const auto& section) {
    json& j = out[name];
    j = json::object();
    each_field(section, [&](const char* key, const auto& v) { j[key] = field_json(v); });
  });
  return out;
}

PolicyConfig config_from_json(const json& j, const std::string& source) {
  // the defaults with the given values over them (unknown keys and wrong types refused), then read
  json full = to_json(PolicyConfig{});
  overlay(full, j, source, "");
  PolicyConfig c;
  each_section(c, [&](const char* name, auto& section) {
    const json& js = full.at(name);
    each_field(section, [&](const char* key, auto& v) {
      read_field(js.at(key), v, source + ": '" + name + "." + key + "'");
    });
  });
  validate(c, source);
  return c;
}

PolicyConfig load_config_file(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw InputError("config file '" + path.string() + "' does not exist or cannot be read");
  } catch (const YAML::Exception& e) {
    throw InputError("config file '" + path.string() + "' is not valid YAML: " + e.what());
  }
  if (root.IsNull()) return PolicyConfig{};
  return config_from_json(yaml_to_json(root), "config file '" + path.string() + "'");
}

namespace {

// need(ok, what): throws InputError "<source>: <what>" unless ok
using Need = std::function<void(bool, const std::string&)>;

// the network: sizes, cameras, workspace, readout and anchors
void validate_model(const PolicyConfig& c, const Need& need) {
  need(!c.model.cameras.empty(), "model.cameras is empty");
  need(c.model.image_size >= 16 && c.model.encoder_size >= 16 &&
           c.model.image_size % c.model.encoder_size == 0,
       "model.image_size must be a multiple of model.encoder_size (both >= 16)");
  need(c.model.encoder_size % 8 == 0, "model.encoder_size must be a multiple of 8");
  need(c.model.width > 0 && c.model.heads > 0 && c.model.width % (2 * c.model.heads) == 0,
       "model.width must be a positive multiple of 2 x model.heads");
  need(c.model.width / c.model.heads >= 6,
       "model.width / model.heads must be at least 6 (3-D rotary encoding)");
  need(c.model.cross_layers >= 1 && c.model.ffn_mult >= 1 && c.model.history >= 1 && c.model.max_words >= 1,
       "model sizes must be positive");
  need(c.model.scene_language_layers >= 0 && c.model.scene_language_layers <= 8,
       "model.scene_language_layers must be 0 (off) to 8");
  need((c.model.workspace_hi - c.model.workspace_lo).minCoeff() > 0,
       "model.workspace_hi must exceed workspace_lo");
  need(c.model.position_readout == "anchored" || c.model.position_readout == "absolute",
       "model.position_readout must be anchored or absolute");
  need(c.model.offset_scale > 0, "model.offset_scale must be > 0");
  need(c.model.anchor_loss >= 0 && c.model.anchor_tau > 0,
       "model.anchor_loss must be >= 0 and anchor_tau > 0");
  need(c.model.anchor_target == "keyframe" || c.model.anchor_target == "interaction",
       "model.anchor_target must be keyframe or interaction");
  need(c.model.rotary_wavelengths.size() == 2 && c.model.rotary_wavelengths[0] > 0 &&
           c.model.rotary_wavelengths[1] > 0,
       "model.rotary_wavelengths must be two positive numbers (the first and the last wavelength)");
  need(c.model.anchor_window >= 0, "model.anchor_window must be >= 0 (0 = off)");
  need(c.model.anchor_votes >= 0 && c.model.anchor_votes <= 256,
       "model.anchor_votes must be in [0, 256] (0 = off; else the vote's hidden width)");
  need(c.model.anchor_stride == 4 || c.model.anchor_stride == 8, "model.anchor_stride must be 4 or 8");
  need(c.model.geometry == "xyz" || c.model.geometry == "normals", "model.geometry must be xyz or normals");
  need(c.model.clamp_margin_m >= 0, "model.clamp_margin_m must be >= 0 (m)");
  const std::vector<double>&lo = c.model.position_lo, &hi = c.model.position_hi;
  need(
      (lo.empty() && hi.empty()) ||
          (lo.size() == 3 && hi.size() == 3 && lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2]),
      "model.position_lo and position_hi must both be empty (train writes them) or 3 numbers each, lo <= hi");
}

// the two methods' settings (and what the anchored readout needs of them)
void validate_methods(const PolicyConfig& c, const Need& need) {
  need(
      c.tudp.sigma > 0 && c.tudp.velocity_limit > 0 && c.tudp.radius > 0 && c.tudp.m < 0 && c.tudp.delta >= 0,
      "tudp: sigma, velocity_limit and radius must be > 0, m < 0, delta >= 0");
  need(c.tudp.position_weight > 0, "tudp.position_weight must be > 0");
  need(c.tudp.target_loss >= 0, "tudp.target_loss must be >= 0 (0 = off)");
  need(c.tudp.target_loss == 0 || c.tudp.field_output == "target",
       "tudp.target_loss needs tudp.field_output target");
  need(c.tudp.noise_loss == "squared" || c.tudp.noise_loss == "norm" || c.tudp.noise_loss == "l1",
       "tudp.noise_loss must be norm, squared or l1");
  need(c.tudp.score_loss == "l1" || c.tudp.score_loss == "bce", "tudp.score_loss must be l1 or bce");
  need(c.tudp.field_output == "target" || c.tudp.field_output == "direct",
       "tudp.field_output must be target or direct");
  need(c.tudp.step == TudpStep::kField || c.tudp.field_output == "target",
       "tudp.step target needs tudp.field_output target (a point to step to)");
  need(c.tudp.iterations >= 1 && c.tudp.noisy_per_observation >= 1,
       "tudp.iterations and noisy_per_observation must be >= 1");
  need(c.tudp.near_fraction >= 0 && c.tudp.near_fraction <= 1 && c.tudp.field_near_fraction >= 0 &&
           c.tudp.field_near_fraction <= 1,
       "tudp.near_fraction and field_near_fraction must be in [0, 1]");
  need(c.tudp.start_fraction >= 0 && c.tudp.start_fraction + c.tudp.field_near_fraction <= 1,
       "tudp.start_fraction must be >= 0 and, with field_near_fraction, at most 1");
  need(c.tudp.field_other_fraction >= 0 &&
           c.tudp.field_other_fraction + c.tudp.start_fraction + c.tudp.field_near_fraction <= 1,
       "tudp.field_other_fraction must be >= 0 and, with start_fraction and field_near_fraction, at most 1");
  need(c.tudp.phase1_fraction >= 0 && c.tudp.phase1_fraction < 1, "tudp.phase1_fraction must be in [0, 1)");
  need(c.ddpm.train_timesteps >= 2 && c.ddpm.inference_steps >= 1 &&
           c.ddpm.inference_steps <= c.ddpm.train_timesteps,
       "ddpm: 1 <= inference_steps <= train_timesteps");
  need(c.ddpm.prediction == "epsilon" || c.ddpm.prediction == "sample",
       "ddpm.prediction must be epsilon or sample");
  if (c.model.position_readout == "anchored") {
    need(
        c.train.method != Method::kTudp || c.tudp.field_output == "target",
        "model.position_readout anchored needs tudp.field_output target (an anchor is a point, not a field)");
    need(c.train.method != Method::kDdpm || c.ddpm.prediction == "sample",
         "model.position_readout anchored needs ddpm.prediction sample (an anchor is a point, not noise)");
  }
}

// the training loop: steps, schedule, probes, augmentation, device
void validate_training(const PolicyConfig& c, const Need& need) {
  need(c.train.steps >= 1 && c.train.batch >= 1 && c.train.lr > 0 && c.train.checkpoint_every >= 1 &&
           c.train.log_every >= 1,
       "train: steps, batch, lr, checkpoint_every and log_every must be positive");
  need(c.train.probe_every >= 0 && c.train.probe_samples >= 1, "train: probe_every >= 0, probe_samples >= 1");
  need(c.train.warmup_steps >= 0 && c.train.lr_floor >= 0 && c.train.lr_floor <= 1,
       "train: warmup_steps >= 0 and lr_floor in [0, 1]");
  need(c.train.schedule == "cosine" || c.train.schedule == "constant",
       "train.schedule must be cosine or constant");
  need(c.train.shift_m >= 0 && c.train.yaw_deg >= 0 && c.train.yaw_deg <= 180,
       "train: shift_m >= 0 and yaw_deg in [0, 180]");
  need(c.train.object_shift_m >= 0 && c.train.object_shift_m <= 0.5 && c.train.object_yaw_deg >= 0 &&
           c.train.object_yaw_deg <= 180,
       "train: object_shift_m in [0, 0.5] (metres) and object_yaw_deg in [0, 180]");
  need(c.train.history_noise_m >= 0 && c.train.history_noise_m <= 0.5,
       "train.history_noise_m must be in [0, 0.5] (metres)");
  need(c.train.start_weight > 0 && c.train.start_weight <= 100,
       "train.start_weight must be in (0, 100] (1 = every sample alike)");
  need(c.train.ema >= 0 && c.train.ema < 1, "train.ema must be in [0, 1) (0 = off)");
  need(c.train.device == "auto" || c.train.device == "cpu" || c.train.device == "cuda",
       "train.device must be auto, cpu or cuda");
}

}  // namespace

void validate(const PolicyConfig& c, const std::string& source) {
  const Need need = [&](bool ok, const std::string& what) {
    if (!ok) throw InputError(source + ": " + what);
  };
  validate_methods(c, need);
  validate_model(c, need);
  validate_training(c, need);
}

}  // namespace tudp::policy
