#pragma once
// Outputs appear complete or not at all: write to a temporary name beside the
// target, then rename into place. On any exception the temporary is removed.

#include <functional>
#include <string>

namespace clamber {

// Calls write(temporaryPath); when it returns, renames temporaryPath to path.
// Throws InputError naming `path` when the folder is not writable.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporaryPath)>& write);

// Convenience: writes `contents` atomically.
void writeTextAtomically(const std::string& path, const std::string& contents);

}  // namespace clamber
