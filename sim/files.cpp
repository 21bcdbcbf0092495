#include "sim/files.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "sim/error.h"

namespace fs = std::filesystem;

namespace tudp {

void write_file_atomic(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError("cannot write '" + file.string() + "': " + std::strerror(errno));
    }
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError("cannot write '" + file.string() + "' (the write failed; is the disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw InputError("cannot write '" + file.string() + "': " + ec.message());
  }
}

void create_output_directory(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("cannot create " + what + " '" + dir.string() + "': " + ec.message());
  if (!fs::is_directory(dir, ec)) throw InputError(what + " '" + dir.string() + "' is not a directory");
}

void replace_directory(const fs::path& out_arg, const std::string& what,
                       const std::function<void(const fs::path&)>& fill) {
  fs::path out = out_arg.lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  if (out.empty()) throw InputError("--out: expected a directory for the " + what);
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  // hidden siblings: the directory being written and the one it replaces
  std::string hidden = ".";
  hidden += out.filename().string();
  hidden += '.';
  hidden += std::to_string(::getpid());
  const fs::path tmp = parent / (hidden + ".tmp"), old = parent / (hidden + ".old");
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError("--out '" + out.string() + "': exists and is not a directory");
  fs::create_directories(parent, ec);
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec))
    throw InputError("--out '" + out.string() + "': cannot create '" + tmp.string() + "' (" + ec.message() +
                     ")");
  try {
    fill(tmp);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  // the previous directory moves aside only once the new one is complete
  const bool replace = fs::exists(out, ec);
  if (replace) fs::rename(out, old, ec);
  if (!ec) fs::rename(tmp, out, ec);
  if (ec) {
    const std::string why = ec.message();
    if (replace && !fs::exists(out)) fs::rename(old, out, ec);
    fs::remove_all(tmp, ec);
    throw InputError("--out '" + out.string() + "': cannot move the " + what + " into place (" + why + ")");
  }
  if (replace) fs::remove_all(old, ec);
}

}  // namespace tudp
