// The trainer's console over standard input or a Unix socket; see console_link.hpp.
#include "console_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace gd::firmware {

void ConsoleLink::use_stdin() {
  close();
  mode_ = Mode::stdin_lines;
  eof_ = false;
  n_ = 0;
}

bool ConsoleLink::listen(const char* path) {
  close();
  const std::size_t len = std::strlen(path);
  sockaddr_un a{};
  if (len == 0 || len >= sizeof(a.sun_path)) {
    std::snprintf(why_.data(), why_.size(), "the console socket path is empty or longer than %zu characters: %s", sizeof(a.sun_path) - 1, path);
    return false;
  }
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, path, len + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    std::snprintf(why_.data(), why_.size(), "console socket: %s", std::strerror(errno));
    return false;
  }
  struct stat st {};
  if (::lstat(path, &st) == 0 && S_ISSOCK(st.st_mode)) (void)::unlink(path);  // left by an earlier run
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0 || ::listen(fd, 1) != 0) {
    std::snprintf(why_.data(), why_.size(), "console socket %s: %s", path, std::strerror(errno));
    ::close(fd);
    return false;
  }
  (void)::chmod(path, 0660);
  listen_fd_ = fd;
  std::memcpy(path_.data(), path, len + 1);
  mode_ = Mode::socket;
  eof_ = false;
  n_ = 0;
  return true;
}

void ConsoleLink::drop_client() {
  if (client_ >= 0) ::close(client_);
  client_ = -1;
  n_ = 0;
}

void ConsoleLink::poll(void (*on_line)(void* ctx, std::string_view line), void* ctx) {
  int fd = -1;
  if (mode_ == Mode::stdin_lines) {
    if (eof_) return;
    fd = 0;
  } else if (mode_ == Mode::socket) {
    if (client_ < 0) {
      client_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (client_ < 0) return;  // nobody yet (EAGAIN) or a failed accept: tried again next tick
      n_ = 0;
      reply("guidedog: trainer mode; the teach verbs (help lists them), abort ends it without saving\n");
    }
    fd = client_;
  } else {
    return;
  }
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return;
  const ssize_t got = ::read(fd, buf_.data() + n_, buf_.size() - n_);
  if (got <= 0) {
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) return;
    if (mode_ == Mode::stdin_lines) eof_ = true;
    else drop_client();  // the trainer's ssh went away: the next connection goes on with the teaching
    return;
  }
  n_ += static_cast<std::size_t>(got);
  for (;;) {
    char* nl = static_cast<char*>(std::memchr(buf_.data(), '\n', n_));
    if (!nl) {
      if (n_ == buf_.size()) {
        reply("teach: a line longer than 511 characters was dropped\n");
        n_ = 0;
      }
      return;
    }
    const std::size_t line_n = static_cast<std::size_t>(nl - buf_.data());
    on_line(ctx, std::string_view(buf_.data(), line_n));
    if (mode_ == Mode::closed || (mode_ == Mode::socket && client_ < 0)) return;  // closed by the line's handler
    const std::size_t rest = n_ - line_n - 1;
    std::memmove(buf_.data(), nl + 1, rest);
    n_ = rest;
  }
}

void ConsoleLink::reply(std::string_view text) {
  if (mode_ == Mode::stdin_lines) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  } else if (mode_ == Mode::socket && client_ >= 0) {
    (void)::send(client_, text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  }
}

void ConsoleLink::close() {
  if (mode_ == Mode::socket) {
    reply("guidedog: trainer mode ended\n");
    drop_client();
    if (listen_fd_ >= 0) ::close(listen_fd_);
    listen_fd_ = -1;
    if (path_[0]) (void)::unlink(path_.data());
  }
  path_[0] = '\0';
  mode_ = Mode::closed;
  n_ = 0;
}

}  // namespace gd::firmware
