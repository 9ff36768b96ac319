// stderr replaced by a line-prefixing stream (glibc fopencookie) when it is the journal's stream.
#include "journal_stream.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace gd::hal {
namespace {

struct Prefixer {
  int fd = 2;
  bool at_line_start = true;
};

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

ssize_t prefixed_write(void* cookie, const char* buf, std::size_t size) {
  auto* s = static_cast<Prefixer*>(cookie);
  std::size_t start = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (s->at_line_start) {
      if (!write_all(s->fd, "<3>", 3)) return -1;
      s->at_line_start = false;
    }
    if (buf[i] == '\n') {
      if (!write_all(s->fd, buf + start, i + 1 - start)) return -1;
      start = i + 1;
      s->at_line_start = true;
    }
  }
  if (start < size && !write_all(s->fd, buf + start, size - start)) return -1;
  return static_cast<ssize_t>(size);
}

}  // namespace

bool journal_priorities_for_stderr() {
  const char* js = std::getenv("JOURNAL_STREAM");
  if (!js) return false;
  // The journal is a socket: without this, stdout would be block-buffered and progress lines would reach
  // the journal only kilobytes later (or at exit).
  setvbuf(stdout, nullptr, _IOLBF, 0);
  unsigned long long dev = 0, ino = 0;
  if (std::sscanf(js, "%llu:%llu", &dev, &ino) != 2) return false;
  struct stat st {};
  if (fstat(2, &st) != 0 || st.st_dev != dev || st.st_ino != ino) return false;  // stderr redirected elsewhere
  static Prefixer prefixer;  // lives as long as the process
  cookie_io_functions_t io{};
  io.write = prefixed_write;
  FILE* f = fopencookie(&prefixer, "w", io);
  if (!f) return false;
  setvbuf(f, nullptr, _IOLBF, 0);
  stderr = f;  // glibc: stderr is an assignable FILE*
  return true;
}

}  // namespace gd::hal
