// Writing files the one way: to a temporary name beside the file, checked, then renamed into place, so
// that a crash or a full disk never leaves half a config.json or summary.json, and every failure is an
// InputError that names the file. And directories, created with an error that names the flag.
#pragma once

#include <filesystem>
#include <string>

namespace tudp {

// `text` into `file` through `file`.tmp and a rename; throws InputError naming `file` when the
// directory is missing or unwritable, or the write fails (the old file, if any, is then untouched)
void write_file_atomic(const std::filesystem::path& file, const std::string& text);

// `dir` and its parents; throws InputError "cannot create <what> '<dir>': <reason>" (what: "output
// directory (--out)", say) when it cannot be made or is not a directory
void create_output_directory(const std::filesystem::path& dir, const std::string& what);

}  // namespace tudp
