// A dataset episode's meta.json and low_dim.json (tasks::read_episode: train, probe, export, video).
// The input is meta.json's bytes, a NUL byte, then low_dim.json's; the images they name are absent,
// which read_episode must refuse by name as well
#include <algorithm>

#include "tasks/dataset.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tudp::fuzz::text_of(data, size);
  const std::size_t cut = std::min(text.find('\0'), text.size());
  const auto dir = tudp::fuzz::scratch_dir("episode") / "episode0";
  std::filesystem::create_directories(dir);
  tudp::fuzz::write_file(dir / "meta.json", text.substr(0, cut));
  tudp::fuzz::write_file(dir / "low_dim.json", cut < text.size() ? text.substr(cut + 1) : std::string());
  tudp::fuzz::returns_or_refuses([&] { (void)tudp::tasks::read_episode(dir); });
  return 0;
}
