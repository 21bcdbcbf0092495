// Writing files the one way: to a temporary name beside the file, checked, then renamed into place, so
// that a crash or a full disk never leaves half a config.json or summary.json, and every failure is an
// InputError that names the file. And directories, created with an error that names the flag.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace tudp {

// `text` into `file` through `file`.tmp and a rename; throws InputError naming `file` when the
// directory is missing or unwritable, or the write fails (the old file, if any, is then untouched)
void write_file_atomic(const std::filesystem::path& file, const std::string& text);

// `dir` and its parents; throws InputError "cannot create <what> '<dir>': <reason>" (what: "output
// directory (--out)", say) when it cannot be made or is not a directory
void create_output_directory(const std::filesystem::path& dir, const std::string& what);

// Fills a hidden sibling of `out` with `fill` and only then puts it in place of `out` (the previous
// directory moved aside and removed once the new one is in), so a failure or a crash never leaves half
// of it; on a throw of `fill` nothing changes. InputError "--out '<out>': ..." naming `what` (e.g.
// "report") when `out` is a file or the swap fails.
void replace_directory(const std::filesystem::path& out, const std::string& what,
                       const std::function<void(const std::filesystem::path&)>& fill);

}  // namespace tudp
