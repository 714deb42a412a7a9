#pragma once
// Reading untrusted input files with a size limit, and parsing JSON documents safely.
//
// readInputFile reads at most `maxBytes` (a limit of geometry/Limits.h) and never trusts a
// size the system reports: /dev/zero, a FIFO or a growing file are read in chunks and
// refused once over the limit. parseJsonDocument refuses nesting deeper than
// limits::kJsonDepth and turns nlohmann's errors into one line naming the file and line
// ("scene.json: line 12: number 1e400 is out of range"). Both throw InputError.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace clamber {

// The whole file. `what` names it in errors ("scene file"). Throws InputError for a missing
// file, a folder, a read error or more than `maxBytes` bytes ("... (limit kJsonFileBytes = ...)").
std::string readInputFile(const std::string& path, std::uint64_t maxBytes, const std::string& what);

// Parses `text` (the contents of `path`) as one JSON document.
nlohmann::ordered_json parseJsonDocument(const std::string& text, const std::string& path);

// readInputFile with limits::kJsonFileBytes, then parseJsonDocument.
nlohmann::ordered_json readJsonFile(const std::string& path, const std::string& what);

}  // namespace clamber
