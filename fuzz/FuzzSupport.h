#pragma once
// What every fuzz target promises: a reader given any bytes returns or throws InputError
// (bad input, exit 2). Any other exception, a crash, a sanitizer report, a hang (> 5 s with
// -timeout=5) or memory beyond -rss_limit_mb is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "geometry/Error.h"

namespace clamber::fuzz {

inline std::string bytesOf(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `read`; bad input is the expected outcome, anything else escapes to libFuzzer.
template <class Read>
int expectReadOrInputError(Read read) {
  try {
    read();
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace clamber::fuzz
