// A checkpoint's meta record (policy::read_checkpoint_meta after the archive: eval, probe, field,
// train --resume), through to the config it was trained with
#include "policy/trainer.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tudp::fuzz::text_of(data, size);
  tudp::fuzz::returns_or_refuses([&] {
    const std::string source = "checkpoint 'fuzz.ckpt'";
    const nlohmann::json meta = tudp::policy::parse_checkpoint_meta(text, source);
    tudp::policy::validate(tudp::policy::config_from_json(tudp::policy::checkpoint_config(meta), source),
                           source);
  });
  return 0;
}
