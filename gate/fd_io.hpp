// Writing a whole message to a pipe, retried across interrupted and partial writes: the one
// primitive of the gate's worker protocol (gate/worker.hpp) on both sides.
#pragma once

#include <unistd.h>

#include <cerrno>
#include <string_view>

namespace rasterproof::gate {

// False when the reader has gone (or another write error).
inline bool write_all(int fd, std::string_view s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    off += std::size_t(n);
  }
  return true;
}

}  // namespace rasterproof::gate
