#include "geometry/AtomicWrite.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "geometry/Error.h"

namespace clamber {

void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(path, "folder does not exist");
  const std::string temporary =
      (folder / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  try {
    write(temporary);
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw InputError(path, "cannot write output");
  }
}

void writeTextAtomically(const std::string& path, const std::string& contents) {
  writeFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw InputError(path, "cannot open for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) throw InputError(path, "write failed");
  });
}

}  // namespace clamber
