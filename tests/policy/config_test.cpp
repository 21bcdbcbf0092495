// The policy config's YAML reader: scalars typed as YAML 1.2's core schema types them, and the
// overlay on the defaults refusing what does not fit.
#include "policy/config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/error.h"

namespace tudp::policy {
namespace {

using nlohmann::json;

TEST(ConfigYamlTest, ScalarsAreTypedAsYamlTypesThem) {
  const json j = yaml_text_to_json(
      "quoted: \"10\"\nsingle: 'true'\ntagged: !!str 5\nint: 10\nneg: -3\nhex: 0x1F\noct: 0o17\n"
      "half: .5\nexp: 1e3\ninf: .inf\nninf: -.inf\nnan: .nan\nnull_word: null\ntilde: ~\nempty:\n"
      "yes_word: True\nno_word: FALSE\nword: hello\nversion: 1.2.3\nlist: [1, \"2\", ~, .25]\n",
      "'test.yaml'");
  EXPECT_EQ(j["quoted"], json("10"));
  EXPECT_EQ(j["single"], json("true"));
  EXPECT_EQ(j["tagged"], json("5"));
  EXPECT_EQ(j["int"], json(10));
  EXPECT_TRUE(j["int"].is_number_integer());
  EXPECT_EQ(j["neg"], json(-3));
  EXPECT_EQ(j["hex"], json(31));
  EXPECT_EQ(j["oct"], json(15));
  EXPECT_TRUE(j["half"].is_number_float());
  EXPECT_DOUBLE_EQ(j["half"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["exp"].get<double>(), 1000.0);
  EXPECT_TRUE(std::isinf(j["inf"].get<double>()) && j["inf"].get<double>() > 0);
  EXPECT_TRUE(std::isinf(j["ninf"].get<double>()) && j["ninf"].get<double>() < 0);
  EXPECT_TRUE(std::isnan(j["nan"].get<double>()));
  EXPECT_TRUE(j["null_word"].is_null());
  EXPECT_TRUE(j["tilde"].is_null());
  EXPECT_TRUE(j["empty"].is_null());
  EXPECT_EQ(j["yes_word"], json(true));
  EXPECT_EQ(j["no_word"], json(false));
  EXPECT_EQ(j["word"], json("hello"));
  EXPECT_EQ(j["version"], json("1.2.3"));
  EXPECT_EQ(j["list"], json::parse("[1, \"2\", null, 0.25]"));
}

std::filesystem::path write_yaml(const std::string& name, const std::string& text) {
  const auto p =
      std::filesystem::temp_directory_path() / ("tudp_config_test_" + std::to_string(getpid()) + name);
  std::ofstream(p) << text;
  return p;
}

TEST(ConfigYamlTest, TheOverlayTakesNumbersAndRefusesAQuotedOne) {
  const PolicyConfig c = load_config_file(write_yaml("ok.yaml", "train: {lr: .5, steps: 7}\n"));
  EXPECT_DOUBLE_EQ(c.train.lr, 0.5);
  EXPECT_EQ(c.train.steps, 7);
  try {
    load_config_file(write_yaml("bad.yaml", "train: {steps: \"10\"}\n"));
    FAIL() << "a quoted number was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("setting 'train.steps' has the wrong type (expected number)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load_config_file(write_yaml("null.yaml", "train: {steps: ~}\n")), InputError);
}

TEST(ConfigJsonTest, EveryFieldRoundTripsThroughConfigJson) {
  PolicyConfig c;
  c.model.cameras = {"front", "wrist"};
  c.model.workspace_lo = sim::Vec3(-0.25, -0.5, 0.75);
  c.model.rotary_wavelengths = {1.0, 0.2};
  c.model.anchor_votes = 8;
  c.model.anchor_target = "interaction";
  c.tudp.radius = 0.2;
  c.tudp.noise_loss = "l1";
  c.tudp.early_termination = false;
  c.tudp.clip_sample = true;
  c.tudp.score_in_phase2 = true;
  c.tudp.field_other_fraction = 0.25;
  c.model.context_first = true;
  c.model.scene_language_layers = 2;
  c.model.clamp_position = true;
  c.model.clamp_margin_m = 0.02;
  c.model.position_lo = {-0.1, -0.2, 0.76};
  c.model.position_hi = {0.4, 0.3, 1.3};
  c.ddpm.inference_steps = 10;
  c.train.method = Method::kDdpm;
  c.train.seed = 18446744073709551557ull;  // beyond int64
  c.train.object_yaw_deg = 15;
  c.train.start_weight = 3;
  const json j = to_json(c);
  // the four sections in order, each with its fields, none twice
  ASSERT_EQ(j.size(), 4u);
  EXPECT_EQ(j.begin().key(), "ddpm");  // nlohmann's object keeps its keys sorted
  EXPECT_EQ(j["model"].size(), 33u);
  EXPECT_EQ(j["tudp"].size(), 26u);
  EXPECT_EQ(j["ddpm"].size(), 7u);
  EXPECT_EQ(j["train"].size(), 24u);
  const PolicyConfig back = config_from_json(j, "test");
  EXPECT_EQ(to_json(back), j);
  EXPECT_EQ(back.train.seed, c.train.seed);
  EXPECT_EQ(back.train.object_yaw_deg, 15);
  EXPECT_EQ(back.train.start_weight, 3);
  EXPECT_EQ(back.tudp.field_other_fraction, 0.25);
  EXPECT_TRUE(back.model.context_first);
  EXPECT_EQ(back.model.scene_language_layers, 2);
  EXPECT_EQ(back.model.workspace_lo, c.model.workspace_lo);
  EXPECT_EQ(back.model.cameras, c.model.cameras);
  EXPECT_EQ(back.model.anchor_target, "interaction");
  EXPECT_FALSE(back.tudp.early_termination);
  EXPECT_TRUE(back.tudp.clip_sample);
  EXPECT_TRUE(back.tudp.score_in_phase2);
}

TEST(ConfigJsonTest, AVectorOfTheWrongLengthIsNamed) {
  try {
    config_from_json(json{{"model", {{"workspace_lo", {0.0, 1.0}}}}}, "config file 'c.yaml'");
    FAIL() << "taken";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "config file 'c.yaml': 'model.workspace_lo' needs 3 numbers");
  }
}

}  // namespace
}  // namespace tudp::policy

namespace tudp::policy {
namespace {

// validate refuses `c` with a message that contains `expected`
void expect_refused(const PolicyConfig& c, const std::string& expected) {
  try {
    validate(c, "test");
    ADD_FAILURE() << "taken, expected a refusal naming: " << expected;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(ConfigYamlTest, TheAnchorTargetIsOneOfTwo) {
  PolicyConfig c;
  c.model.anchor_target = "handle";
  expect_refused(c, "model.anchor_target must be keyframe or interaction");
}

TEST(ConfigYamlTest, PhaseTwosSharesAddUpToAtMostOne) {
  PolicyConfig c;
  c.tudp.field_near_fraction = 0.5;
  c.tudp.field_other_fraction = 0.25;
  c.tudp.start_fraction = 0.25;
  EXPECT_NO_THROW(validate(c, "test"));
  c.tudp.field_other_fraction = 0.3;
  expect_refused(
      c,
      "tudp.field_other_fraction must be >= 0 and, with start_fraction and field_near_fraction, at most 1");
  c.tudp.field_other_fraction = -0.1;
  expect_refused(c, "tudp.field_other_fraction must be >= 0");
  EXPECT_EQ(config_from_json(nlohmann::json::parse(R"({"tudp": {"field_other_fraction": 0.25}})"), "t")
                .tudp.field_other_fraction,
            0.25);
  EXPECT_EQ(PolicyConfig{}.tudp.field_other_fraction, 0.0) << "off: the paper's sampling";
}

TEST(ConfigYamlTest, ATargetLossNeedsTheTargetOutput) {
  PolicyConfig c;
  c.tudp.target_loss = 0.1;
  EXPECT_NO_THROW(validate(c, "test"));
  c.tudp.field_output = "direct";
  expect_refused(c, "tudp.target_loss needs tudp.field_output target");
  c.tudp.target_loss = -1;
  c.tudp.field_output = "target";
  EXPECT_THROW(validate(c, "test"), InputError);
}

// found by tests/fuzz's policy_config target: a list of numbers with a string in it
TEST(ConfigYamlTest, AListWithAStringInItIsANamedError) {
  try {
    config_from_json(yaml_text_to_json("model: {rotary_wavelengths: [2.0, p.1]}", "t"), "config 't'");
    ADD_FAILURE() << "taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'model.rotary_wavelengths' has the wrong type"), std::string::npos)
        << e.what();
  }
}

TEST(ConfigYamlTest, TheStepIsTargetOrTheFieldAndTheTargetNeedsAPoint) {
  PolicyConfig c;
  EXPECT_EQ(c.tudp.step, TudpStep::kTarget) << "the default since round 10 of the study";
  EXPECT_NO_THROW(validate(c, "test"));
  c.tudp.field_output = "direct";
  expect_refused(c, "tudp.step target needs tudp.field_output target");
  c.tudp.step = TudpStep::kField;
  c.model.position_readout = "absolute";  // the direct output cannot feed the anchored readout
  EXPECT_NO_THROW(validate(c, "test")) << "the paper's step reads any output";
  EXPECT_EQ(config_from_json(nlohmann::json::parse(R"({"tudp": {"step": "field"}})"), "t").tudp.step,
            TudpStep::kField);
  EXPECT_EQ(to_json(c)["tudp"]["step"], "field") << "written by its name";
  try {
    config_from_json(nlohmann::json::parse(R"({"tudp": {"step": "jump"}})"), "t");
    ADD_FAILURE() << "tudp.step 'jump' accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t: 'tudp.step' must be one of target, field, not 'jump'");
  }
}

TEST(ConfigYamlTest, TheMethodIsOneOfTwoNamesReadOnce) {
  EXPECT_EQ(parse_method("tudp"), Method::kTudp);
  EXPECT_EQ(parse_method("ddpm"), Method::kDdpm);
  EXPECT_STREQ(to_string(Method::kDdpm), "ddpm");
  try {
    parse_method("oracle");
    ADD_FAILURE() << "method 'oracle' accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "method 'oracle': expected one of tudp, ddpm");
  }
  try {
    config_from_json(nlohmann::json::parse(R"({"train": {"method": "TUDP"}})"), "t");
    ADD_FAILURE() << "train.method 'TUDP' accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t: 'train.method' must be one of tudp, ddpm, not 'TUDP'");
  }
}

TEST(ConfigYamlTest, TheAverageTheProprioceptionNoiseTheObjectsAugmentationAndTheStartWeightAreBounded) {
  PolicyConfig c;
  c.train.ema = 0.999;
  c.train.history_noise_m = 0.05;
  EXPECT_NO_THROW(validate(c, "test"));
  c.train.ema = 1.0;
  expect_refused(c, "train.ema must be in [0, 1)");
  c.train.ema = 0;
  c.train.history_noise_m = -0.01;
  expect_refused(c, "train.history_noise_m must be in [0, 0.5]");
  c.train.history_noise_m = 0;
  c.train.object_yaw_deg = 20;
  c.train.object_shift_m = 0.05;
  EXPECT_NO_THROW(validate(c, "test"));
  c.train.object_shift_m = 0.6;
  expect_refused(c, "train: object_shift_m in [0, 0.5] (metres) and object_yaw_deg in [0, 180]");
  c.train.object_shift_m = 0;
  c.train.object_yaw_deg = -1;
  expect_refused(c, "train: object_shift_m in [0, 0.5] (metres) and object_yaw_deg in [0, 180]");
  c.train.object_yaw_deg = 0;
  c.train.start_weight = 0;
  expect_refused(c, "train.start_weight must be in (0, 100]");
  c.train.start_weight = 3;
  EXPECT_NO_THROW(validate(c, "test"));
}

}  // namespace
}  // namespace tudp::policy
