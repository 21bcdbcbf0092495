// What every fuzz target holds a reader of outside input to: whatever the bytes, it returns or it
// refuses them with sim::InputError (which names the input). Any other exception reaches
// std::terminate and aborts, and the sanitizers abort on memory errors and undefined behaviour, so
// libFuzzer keeps the input that did it (tools/sanitize.sh, README "Sanitizers and fuzzing").
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/error.h"

namespace tudp::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

template <class F>
void returns_or_refuses(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

// a directory of this process for the readers that take a path, made once
inline const std::filesystem::path& scratch_dir(const char* name) {
  static const std::filesystem::path dir = [name] {
    const auto p = std::filesystem::temp_directory_path() /
                   ("tudp_fuzz_" + std::string(name) + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return dir;
}

inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

}  // namespace tudp::fuzz
