#include "sim/files.h"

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

}  // namespace tudp
