#include "geometry/AtomicWrite.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

#include "geometry/Error.h"

namespace clamber {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void cannotWrite(const std::string& path, int error) {
  throw InputError(path, std::string("cannot write: ") + std::strerror(error));
}

fs::path folderOf(const std::string& path) {
  const fs::path target(path);
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

// A name beside the target that no other file or concurrent run uses.
std::string temporaryName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return (folderOf(path) / ("." + fs::path(path).filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                            std::to_string(counter++)))
      .string();
}

void syncFile(const std::string& file, const std::string& reportAs) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) cannotWrite(reportAs, errno);
  const int synced = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (synced != 0) cannotWrite(reportAs, error);
}

// Every byte written (short writes retried), fsynced and closed, each step checked.
void writeBytes(const std::string& file, const std::string& bytes, const std::string& reportAs) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) cannotWrite(reportAs, errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      cannotWrite(reportAs, error);
    }
    done += std::size_t(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    cannotWrite(reportAs, error);
  }
  if (::close(fd) != 0) cannotWrite(reportAs, errno);
}

}  // namespace

void OutputSet::addText(const std::string& path, std::string contents) {
  entries_.push_back({path, std::move(contents), {}});
}

void OutputSet::add(const std::string& path, Writer writer) { entries_.push_back({path, {}, std::move(writer)}); }

void OutputSet::commit() {
  std::vector<Entry> entries = std::move(entries_);
  entries_.clear();
  std::vector<std::string> temporaries;
  auto removeTemporaries = [&] {
    std::error_code ignored;
    for (const std::string& t : temporaries) fs::remove(t, ignored);
  };
  try {
    for (const Entry& entry : entries) {
      std::error_code ec;
      if (!fs::is_directory(folderOf(entry.path), ec)) throw InputError(entry.path, "folder does not exist");
      if (fs::is_directory(entry.path, ec)) throw InputError(entry.path, "is a folder");
      temporaries.push_back(temporaryName(entry.path));
      if (entry.writer) {
        entry.writer(temporaries.back());
        syncFile(temporaries.back(), entry.path);
      } else {
        writeBytes(temporaries.back(), entry.contents, entry.path);
      }
    }
  } catch (...) {
    removeTemporaries();
    throw;
  }
  std::set<std::string> folders;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (::rename(temporaries[i].c_str(), entries[i].path.c_str()) != 0) {
      const int error = errno;
      temporaries.erase(temporaries.begin(), temporaries.begin() + long(i));
      removeTemporaries();
      cannotWrite(entries[i].path, error);
    }
    folders.insert(folderOf(entries[i].path).string());
  }
  // The renames themselves reach the disk with their folders.
  for (const std::string& folder : folders) {
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
}

void writeFileAtomically(const std::string& path, const OutputSet::Writer& write) {
  OutputSet outputs;
  outputs.add(path, write);
  outputs.commit();
}

void writeTextAtomically(const std::string& path, const std::string& contents) {
  OutputSet outputs;
  outputs.addText(path, contents);
  outputs.commit();
}

}  // namespace clamber
