// The trainer's console: lines of teach verbs from standard input (`guidedog teach --console`) or from
// a Unix socket the running firmware listens on in the trainer mode (`guidedog console` connects to it
// over ssh). Polled from the loop: non-blocking, one client at a time, fixed buffers, no heap.
#pragma once
#include <array>
#include <cstddef>
#include <string_view>

namespace gd::firmware {

class ConsoleLink {
 public:
  ConsoleLink() = default;
  ConsoleLink(const ConsoleLink&) = delete;
  ConsoleLink& operator=(const ConsoleLink&) = delete;
  ~ConsoleLink() { close(); }

  // Lines from standard input; replies go to standard output.
  void use_stdin();
  // Listens on `path` (a stale socket file there is replaced; the file is made 0660 so that the
  // firmware's group can connect). False with the reason in why() (a path too long, a directory that
  // is not there, no permission).
  bool listen(const char* path);
  bool open() const { return mode_ != Mode::closed; }
  bool connected() const { return client_ >= 0 || mode_ == Mode::stdin_lines; }
  bool at_end() const { return eof_; }  // standard input ended (a socket client may come again)
  const char* why() const { return why_.data(); }
  const char* path() const { return path_.data(); }

  // Takes what has arrived and calls on_line(ctx, line) for each complete line (without its newline).
  // An over-long line is dropped with a reply saying so.
  void poll(void (*on_line)(void* ctx, std::string_view line), void* ctx);
  // To the trainer (the connected client, or standard output); a reply that does not fit the socket
  // now is dropped rather than waited for: the loop never blocks on the trainer.
  void reply(std::string_view text);
  void reply_line(std::string_view prefix, std::string_view text) {  // prefix, text and a newline
    reply(prefix);
    reply(text);
    reply("\n");
  }
  // Ends the trainer mode: the client is told and disconnected, the socket file removed.
  void close();

 private:
  enum class Mode { closed, stdin_lines, socket };
  Mode mode_ = Mode::closed;
  int listen_fd_ = -1, client_ = -1;
  bool eof_ = false;
  std::array<char, 512> buf_{};
  std::size_t n_ = 0;
  std::array<char, 108> path_{};  // sockaddr_un's sun_path
  std::array<char, 160> why_{};
  void drop_client();
};

}  // namespace gd::firmware
