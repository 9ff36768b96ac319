// ARCOS/P2OS packet framing shared by the firmware's Pioneer link and the simulated robot (see docs/pioneer_protocol.md).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace gd::arcos {

constexpr std::uint8_t kHeader0 = 0xFA;
constexpr std::uint8_t kHeader1 = 0xFB;
// COUNT is one byte, so a packet is at most 3 + 255 bytes; the spec limit is 200.
constexpr std::size_t kMaxPacketBytes = 258;
constexpr std::size_t kMaxDataBytes = kMaxPacketBytes - 6;

// Command numbers (host -> robot), from the protocol document's command table.
enum Cmd : std::uint8_t {
  PULSE = 0, SYNC0 = 0, OPEN = 1, SYNC1 = 1, CLOSE = 2, SYNC2 = 2, ENABLE = 4, SETA = 5, SETV = 6,
  SETO = 7, MOVE = 8, ROTATE = 9, SETRV = 10, VEL = 11, HEAD = 12, DHEAD = 13, SAY = 15,
  CONFIG = 18, ENCODER = 19, RVEL = 21, SETRA = 23, SONAR = 28, STOP = 29, DIGOUT = 30,
  VEL2 = 32, HOSTBAUD = 50, ESTOP = 55, BATTERYINFO = 62,
};

// Argument type bytes.
constexpr std::uint8_t kArgPosInt = 0x3B;
constexpr std::uint8_t kArgNegInt = 0x1B;
constexpr std::uint8_t kArgString = 0x2B;

// SIP types (robot -> host).
constexpr std::uint8_t kSipStopped = 0x32;
constexpr std::uint8_t kSipMoving = 0x33;
constexpr std::uint8_t kConfigPac = 0x20;

struct Packet {
  std::array<std::uint8_t, kMaxPacketBytes> bytes{};
  std::size_t size = 0;
  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
  std::uint8_t type() const { return bytes[3]; }
  // DATA bytes after TYPE, without the checksum.
  std::span<const std::uint8_t> data() const { return {bytes.data() + 4, size - 6}; }
};

// Checksum over TYPE+DATA: big-endian word sum, odd byte XORed into the low byte.
std::uint16_t checksum(std::span<const std::uint8_t> type_and_data);

// Builds a framed packet from TYPE+DATA (asserts the size fits).
Packet frame(std::span<const std::uint8_t> type_and_data);
Packet command(std::uint8_t cmd);
// Signed 16-bit argument in sign-magnitude form, as ARIA's comInt.
Packet command_int(std::uint8_t cmd, int value);
// Two signed chars packed as ARIA's com2Bytes (VEL2: high = left, low = right).
Packet command_2bytes(std::uint8_t cmd, int high, int low);
Packet command_str(std::uint8_t cmd, std::span<const std::uint8_t> str);

// Decodes the argument of a command packet. Returns false if absent or malformed.
bool decode_int_arg(const Packet& p, int& value);

// Streaming receiver: hunts for FA FB, reads COUNT bytes, drops packets with a bad checksum.
class Receiver {
 public:
  // Feeds one byte; returns true when `out` holds a complete, valid packet.
  bool push(std::uint8_t byte, Packet& out);
  // Drops a partial packet (the caller does this after an inter-byte gap).
  void reset() { state_ = State::hunt0; }
  std::uint32_t bad_checksums() const { return bad_checksums_; }
  std::uint32_t junk_bytes() const { return junk_bytes_; }
  std::uint32_t good_packets() const { return good_packets_; }
  bool in_packet() const { return state_ != State::hunt0; }

 private:
  enum class State : std::uint8_t { hunt0, hunt1, count, body };
  State state_ = State::hunt0;
  Packet work_{};
  std::size_t need_ = 0;
  std::uint32_t bad_checksums_ = 0;
  std::uint32_t junk_bytes_ = 0;
  std::uint32_t good_packets_ = 0;
};

// Little-endian writer into a fixed buffer (used to build SIP and CONFIG bodies).
class Writer {
 public:
  explicit Writer(std::uint8_t type) { buf_[0] = type; }
  void u8(std::uint8_t v) { put(v); }
  void i8(std::int8_t v) { put(static_cast<std::uint8_t>(v)); }
  void u16(std::uint16_t v) { put(static_cast<std::uint8_t>(v & 0xFF)); put(static_cast<std::uint8_t>(v >> 8)); }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v) { u16(static_cast<std::uint16_t>(v & 0xFFFF)); u16(static_cast<std::uint16_t>(v >> 16)); }
  void cstr(std::string_view s) { for (char c : s) put(static_cast<std::uint8_t>(c)); put(0); }
  Packet finish() const { return frame({buf_.data(), n_}); }

 private:
  void put(std::uint8_t v);
  std::array<std::uint8_t, kMaxDataBytes + 1> buf_{};
  std::size_t n_ = 1;
};

// Little-endian reader that stops cleanly at the end of the data.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> data) : d_(data) {}
  std::size_t remaining() const { return d_.size() - pos_; }
  bool u8(std::uint8_t& v);
  bool i8(std::int8_t& v);
  bool u16(std::uint16_t& v);
  bool i16(std::int16_t& v);
  bool u32(std::uint32_t& v);
  // A NUL-terminated string into out (truncated to fit, always terminated); false if no NUL is left.
  bool cstr(char* out, std::size_t capacity);

 private:
  std::span<const std::uint8_t> d_;
  std::size_t pos_ = 0;
};

}  // namespace gd::arcos
