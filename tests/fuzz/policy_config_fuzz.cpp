// A policy config file (policy::load_config_file's YAML: `train --config`, a plan's policy section)
#include "policy/config.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tudp::fuzz::text_of(data, size);
  tudp::fuzz::returns_or_refuses([&] {
    const std::string source = "config 'fuzz.yaml'";
    const tudp::policy::PolicyConfig c =
        tudp::policy::config_from_json(tudp::policy::yaml_text_to_json(text, source), source);
    tudp::policy::validate(c, source);
    (void)tudp::policy::to_json(c).dump();
  });
  return 0;
}
