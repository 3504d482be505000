#pragma once
// Progress output of the study runs (runner.cpp, units.cpp, workers.cpp, shards.cpp,
// interference_compare.cpp).

#include <unistd.h>

#include <string>

namespace heliwake::reports {

/// One line on stderr in a single write, so lines of concurrent workers do not interleave.
inline void say_line(const std::string& text) {
  const std::string line = text + "\n";
  const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
  (void)n;
}

}  // namespace heliwake::reports
