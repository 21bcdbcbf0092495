// A sweep plan's YAML (eval::parse_plan: `tudp-bench sweep PLAN.yaml`, `run --preset FILE`)
#include "eval/sweep.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tudp::fuzz::text_of(data, size);
  tudp::fuzz::returns_or_refuses([&] { tudp::eval::parse_plan(text, "plan 'fuzz.yaml'"); });
  return 0;
}
