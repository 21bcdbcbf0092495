#include "policy/config.h"

#include <yaml-cpp/yaml.h>

#include <limits>
#include <regex>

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

template <class T>
T get(const json& j, const char* key) {
  return j.at(key).get<T>();
}

sim::Vec3 get_vec3(const json& j, const char* key, const std::string& source) {
  const auto v = j.at(key).get<std::vector<double>>();
  if (v.size() != 3) throw InputError(source + ": '" + key + "' needs 3 numbers");
  return sim::Vec3(v[0], v[1], v[2]);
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
  return {
      {"model",
       {{"cameras", c.model.cameras},
        {"image_size", c.model.image_size},
        {"encoder_size", c.model.encoder_size},
        {"width", c.model.width},
        {"heads", c.model.heads},
        {"cross_layers", c.model.cross_layers},
        {"ffn_mult", c.model.ffn_mult},
        {"history", c.model.history},
        {"max_words", c.model.max_words},
        {"workspace_lo", vec3(c.model.workspace_lo)},
        {"workspace_hi", vec3(c.model.workspace_hi)},
        {"position_readout", c.model.position_readout},
        {"equivariant", c.model.equivariant},
        {"offset_scale", c.model.offset_scale},
        {"anchor_loss", c.model.anchor_loss},
        {"anchor_tau", c.model.anchor_tau},
        {"rotary_wavelengths", c.model.rotary_wavelengths},
        {"anchor_stride", c.model.anchor_stride},
        {"geometry", c.model.geometry},
        {"history_anchors", c.model.history_anchors},
        {"anchor_features", c.model.anchor_features},
        {"anchor_window", c.model.anchor_window},
        {"anchors_in_workspace", c.model.anchors_in_workspace}}},
      {"tudp",
       {{"sigma", c.tudp.sigma},
        {"velocity_limit", c.tudp.velocity_limit},
        {"radius", c.tudp.radius},
        {"m", c.tudp.m},
        {"delta", c.tudp.delta},
        {"w_open", c.tudp.w_open},
        {"noise_loss", c.tudp.noise_loss},
        {"position_weight", c.tudp.position_weight},
        {"target_loss", c.tudp.target_loss},
        {"score_loss", c.tudp.score_loss},
        {"field_output", c.tudp.field_output},
        {"iterations", c.tudp.iterations},
        {"action_wise", c.tudp.action_wise},
        {"velocity_limited", c.tudp.velocity_limited},
        {"early_termination", c.tudp.early_termination},
        {"phase1_fraction", c.tudp.phase1_fraction},
        {"finetune_encoder", c.tudp.finetune_encoder},
        {"noisy_per_observation", c.tudp.noisy_per_observation},
        {"near_fraction", c.tudp.near_fraction},
        {"field_near_fraction", c.tudp.field_near_fraction},
        {"init_normal", c.tudp.init_normal},
        {"start_fraction", c.tudp.start_fraction}}},
      {"ddpm",
       {{"train_timesteps", c.ddpm.train_timesteps},
        {"inference_steps", c.ddpm.inference_steps},
        {"position_weight", c.ddpm.position_weight},
        {"rotation_weight", c.ddpm.rotation_weight},
        {"w_open", c.ddpm.w_open},
        {"noisy_per_observation", c.ddpm.noisy_per_observation},
        {"prediction", c.ddpm.prediction}}},
      {"train",
       {{"method", c.train.method},
        {"steps", c.train.steps},
        {"batch", c.train.batch},
        {"lr", c.train.lr},
        {"weight_decay", c.train.weight_decay},
        {"warmup_steps", c.train.warmup_steps},
        {"schedule", c.train.schedule},
        {"lr_floor", c.train.lr_floor},
        {"per_phase", c.train.per_phase},
        {"shift_m", c.train.shift_m},
        {"yaw_deg", c.train.yaw_deg},
        {"paraphrases", c.train.paraphrases},
        {"checkpoint_every", c.train.checkpoint_every},
        {"log_every", c.train.log_every},
        {"probe_every", c.train.probe_every},
        {"probe_samples", c.train.probe_samples},
        {"seed", c.train.seed},
        {"threads", c.train.threads},
        {"device", c.train.device}}},
  };
}

PolicyConfig config_from_json(const json& j, const std::string& source) {
  json full = to_json(PolicyConfig{});
  overlay(full, j, source, "");
  PolicyConfig c;
  const json& m = full["model"];
  c.model.cameras = get<std::vector<std::string>>(m, "cameras");
  c.model.image_size = get<int>(m, "image_size");
  c.model.encoder_size = get<int>(m, "encoder_size");
  c.model.width = get<int>(m, "width");
  c.model.heads = get<int>(m, "heads");
  c.model.cross_layers = get<int>(m, "cross_layers");
  c.model.ffn_mult = get<int>(m, "ffn_mult");
  c.model.history = get<int>(m, "history");
  c.model.max_words = get<int>(m, "max_words");
  c.model.workspace_lo = get_vec3(m, "workspace_lo", source);
  c.model.workspace_hi = get_vec3(m, "workspace_hi", source);
  c.model.position_readout = get<std::string>(m, "position_readout");
  c.model.equivariant = get<bool>(m, "equivariant");
  c.model.offset_scale = get<double>(m, "offset_scale");
  c.model.anchor_loss = get<double>(m, "anchor_loss");
  c.model.anchor_tau = get<double>(m, "anchor_tau");
  c.model.rotary_wavelengths = get<std::vector<double>>(m, "rotary_wavelengths");
  c.model.anchor_stride = get<int>(m, "anchor_stride");
  c.model.geometry = get<std::string>(m, "geometry");
  c.model.history_anchors = get<bool>(m, "history_anchors");
  c.model.anchor_features = get<bool>(m, "anchor_features");
  c.model.anchor_window = get<double>(m, "anchor_window");
  c.model.anchors_in_workspace = get<bool>(m, "anchors_in_workspace");
  const json& t = full["tudp"];
  c.tudp.sigma = get<double>(t, "sigma");
  c.tudp.velocity_limit = get<double>(t, "velocity_limit");
  c.tudp.radius = get<double>(t, "radius");
  c.tudp.m = get<double>(t, "m");
  c.tudp.delta = get<double>(t, "delta");
  c.tudp.w_open = get<double>(t, "w_open");
  c.tudp.noise_loss = get<std::string>(t, "noise_loss");
  c.tudp.position_weight = get<double>(t, "position_weight");
  c.tudp.target_loss = get<double>(t, "target_loss");
  c.tudp.score_loss = get<std::string>(t, "score_loss");
  c.tudp.field_output = get<std::string>(t, "field_output");
  c.tudp.iterations = get<int>(t, "iterations");
  c.tudp.action_wise = get<bool>(t, "action_wise");
  c.tudp.velocity_limited = get<bool>(t, "velocity_limited");
  c.tudp.early_termination = get<bool>(t, "early_termination");
  c.tudp.phase1_fraction = get<double>(t, "phase1_fraction");
  c.tudp.finetune_encoder = get<bool>(t, "finetune_encoder");
  c.tudp.noisy_per_observation = get<int>(t, "noisy_per_observation");
  c.tudp.near_fraction = get<double>(t, "near_fraction");
  c.tudp.field_near_fraction = get<double>(t, "field_near_fraction");
  c.tudp.init_normal = get<bool>(t, "init_normal");
  c.tudp.start_fraction = get<double>(t, "start_fraction");
  const json& d = full["ddpm"];
  c.ddpm.train_timesteps = get<int>(d, "train_timesteps");
  c.ddpm.inference_steps = get<int>(d, "inference_steps");
  c.ddpm.position_weight = get<double>(d, "position_weight");
  c.ddpm.rotation_weight = get<double>(d, "rotation_weight");
  c.ddpm.w_open = get<double>(d, "w_open");
  c.ddpm.noisy_per_observation = get<int>(d, "noisy_per_observation");
  c.ddpm.prediction = get<std::string>(d, "prediction");
  const json& tr = full["train"];
  c.train.method = get<std::string>(tr, "method");
  c.train.steps = get<int>(tr, "steps");
  c.train.batch = get<int>(tr, "batch");
  c.train.lr = get<double>(tr, "lr");
  c.train.weight_decay = get<double>(tr, "weight_decay");
  c.train.warmup_steps = get<int>(tr, "warmup_steps");
  c.train.schedule = get<std::string>(tr, "schedule");
  c.train.lr_floor = get<double>(tr, "lr_floor");
  c.train.per_phase = get<bool>(tr, "per_phase");
  c.train.shift_m = get<double>(tr, "shift_m");
  c.train.yaw_deg = get<double>(tr, "yaw_deg");
  c.train.paraphrases = get<bool>(tr, "paraphrases");
  c.train.checkpoint_every = get<int>(tr, "checkpoint_every");
  c.train.log_every = get<int>(tr, "log_every");
  c.train.probe_every = get<int>(tr, "probe_every");
  c.train.probe_samples = get<int>(tr, "probe_samples");
  c.train.seed = get<std::uint64_t>(tr, "seed");
  c.train.threads = get<int>(tr, "threads");
  c.train.device = get<std::string>(tr, "device");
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

void validate(const PolicyConfig& c, const std::string& source) {
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw InputError(source + ": " + what);
  };
  need(c.train.method == "tudp" || c.train.method == "ddpm",
       "train.method must be tudp or ddpm, not '" + c.train.method + "'");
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
  need((c.model.workspace_hi - c.model.workspace_lo).minCoeff() > 0,
       "model.workspace_hi must exceed workspace_lo");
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
  need(c.tudp.iterations >= 1 && c.tudp.noisy_per_observation >= 1,
       "tudp.iterations and noisy_per_observation must be >= 1");
  need(c.tudp.near_fraction >= 0 && c.tudp.near_fraction <= 1 && c.tudp.field_near_fraction >= 0 &&
           c.tudp.field_near_fraction <= 1,
       "tudp.near_fraction and field_near_fraction must be in [0, 1]");
  need(c.tudp.start_fraction >= 0 && c.tudp.start_fraction + c.tudp.field_near_fraction <= 1,
       "tudp.start_fraction must be >= 0 and, with field_near_fraction, at most 1");
  need(c.tudp.phase1_fraction >= 0 && c.tudp.phase1_fraction < 1, "tudp.phase1_fraction must be in [0, 1)");
  need(c.ddpm.train_timesteps >= 2 && c.ddpm.inference_steps >= 1 &&
           c.ddpm.inference_steps <= c.ddpm.train_timesteps,
       "ddpm: 1 <= inference_steps <= train_timesteps");
  need(c.train.steps >= 1 && c.train.batch >= 1 && c.train.lr > 0 && c.train.checkpoint_every >= 1 &&
           c.train.log_every >= 1,
       "train: steps, batch, lr, checkpoint_every and log_every must be positive");
  need(c.model.position_readout == "anchored" || c.model.position_readout == "absolute",
       "model.position_readout must be anchored or absolute");
  need(c.model.offset_scale > 0, "model.offset_scale must be > 0");
  need(c.model.anchor_loss >= 0 && c.model.anchor_tau > 0,
       "model.anchor_loss must be >= 0 and anchor_tau > 0");
  need(c.model.rotary_wavelengths.size() == 2 && c.model.rotary_wavelengths[0] > 0 &&
           c.model.rotary_wavelengths[1] > 0,
       "model.rotary_wavelengths must be two positive numbers (the first and the last wavelength)");
  need(c.model.anchor_window >= 0, "model.anchor_window must be >= 0 (0 = off)");
  need(c.model.anchor_stride == 4 || c.model.anchor_stride == 8, "model.anchor_stride must be 4 or 8");
  need(c.model.geometry == "xyz" || c.model.geometry == "normals", "model.geometry must be xyz or normals");
  need(c.ddpm.prediction == "epsilon" || c.ddpm.prediction == "sample",
       "ddpm.prediction must be epsilon or sample");
  if (c.model.position_readout == "anchored") {
    need(
        c.train.method != "tudp" || c.tudp.field_output == "target",
        "model.position_readout anchored needs tudp.field_output target (an anchor is a point, not a field)");
    need(c.train.method != "ddpm" || c.ddpm.prediction == "sample",
         "model.position_readout anchored needs ddpm.prediction sample (an anchor is a point, not noise)");
  }
  need(c.train.probe_every >= 0 && c.train.probe_samples >= 1, "train: probe_every >= 0, probe_samples >= 1");
  need(c.train.warmup_steps >= 0 && c.train.lr_floor >= 0 && c.train.lr_floor <= 1,
       "train: warmup_steps >= 0 and lr_floor in [0, 1]");
  need(c.train.schedule == "cosine" || c.train.schedule == "constant",
       "train.schedule must be cosine or constant");
  need(c.train.shift_m >= 0 && c.train.yaw_deg >= 0 && c.train.yaw_deg <= 180,
       "train: shift_m >= 0 and yaw_deg in [0, 180]");
  need(c.train.device == "auto" || c.train.device == "cpu" || c.train.device == "cuda",
       "train.device must be auto, cpu or cuda");
}

}  // namespace tudp::policy
