// ARCOS/P2OS packet framing: checksum, command encoders and the streaming receiver.
#include "arcos_packet.hpp"

#include <algorithm>

#include <cassert>
#include <cstdlib>

namespace gd::arcos {

std::uint16_t checksum(std::span<const std::uint8_t> td) {
  std::uint32_t sum = 0;
  std::size_t i = 0;
  for (; i + 1 < td.size(); i += 2) {
    sum = (sum + ((static_cast<std::uint32_t>(td[i]) << 8) | td[i + 1])) & 0xFFFFu;
  }
  if (i < td.size()) sum ^= td[i];
  return static_cast<std::uint16_t>(sum);
}

Packet frame(std::span<const std::uint8_t> td) {
  assert(!td.empty() && td.size() <= kMaxDataBytes + 1);
  Packet p;
  p.bytes[0] = kHeader0;
  p.bytes[1] = kHeader1;
  p.bytes[2] = static_cast<std::uint8_t>(td.size() + 2);
  for (std::size_t i = 0; i < td.size(); ++i) p.bytes[3 + i] = td[i];
  const std::uint16_t c = checksum(td);
  p.bytes[3 + td.size()] = static_cast<std::uint8_t>(c >> 8);
  p.bytes[4 + td.size()] = static_cast<std::uint8_t>(c & 0xFF);
  p.size = td.size() + 5;
  return p;
}

Packet command(std::uint8_t cmd) {
  const std::uint8_t td[1] = {cmd};
  return frame(td);
}

Packet command_int(std::uint8_t cmd, int value) {
  assert(value >= -32767 && value <= 32767);
  const unsigned mag = static_cast<unsigned>(std::abs(value));
  const std::uint8_t td[4] = {cmd, value < 0 ? kArgNegInt : kArgPosInt,
                              static_cast<std::uint8_t>(mag & 0xFF), static_cast<std::uint8_t>(mag >> 8)};
  return frame(td);
}

Packet command_2bytes(std::uint8_t cmd, int high, int low) {
  assert(high >= -128 && high <= 127 && low >= -128 && low <= 127);
  // ARIA: comInt(cmd, (short)(((hi & 0xff) << 8) + (lo & 0xff))), i.e. a 16-bit value sent sign-magnitude.
  const auto v = static_cast<std::int16_t>(static_cast<std::uint16_t>(((high & 0xFF) << 8) + (low & 0xFF)));
  return command_int(cmd, v == -32768 ? -32767 : v);
}

Packet command_str(std::uint8_t cmd, std::span<const std::uint8_t> str) {
  assert(str.size() <= 199);
  std::array<std::uint8_t, 202> td{};
  td[0] = cmd;
  td[1] = kArgString;
  td[2] = static_cast<std::uint8_t>(str.size());
  for (std::size_t i = 0; i < str.size(); ++i) td[3 + i] = str[i];
  return frame({td.data(), str.size() + 3});
}

bool decode_int_arg(const Packet& p, int& value) {
  const auto d = p.data();
  if (d.size() < 3) return false;
  const int mag = d[1] | (d[2] << 8);
  if (d[0] == kArgPosInt) { value = mag; return true; }
  if (d[0] == kArgNegInt) { value = -mag; return true; }
  return false;
}

bool Receiver::push(std::uint8_t b, Packet& out) {
  switch (state_) {
    case State::hunt0:
      if (b == kHeader0) state_ = State::hunt1; else ++junk_bytes_;
      return false;
    case State::hunt1:
      if (b == kHeader1) { state_ = State::count; }
      else if (b == kHeader0) { ++junk_bytes_; }           // FA FA FB: the second FA may start the packet
      else { junk_bytes_ += 2; state_ = State::hunt0; }
      return false;
    case State::count:
      if (b < 3) { ++bad_checksums_; state_ = State::hunt0; return false; }  // cannot hold TYPE + checksum
      work_.bytes[0] = kHeader0; work_.bytes[1] = kHeader1; work_.bytes[2] = b;
      work_.size = 3;
      need_ = b;
      state_ = State::body;
      return false;
    case State::body:
      work_.bytes[work_.size++] = b;
      if (--need_ > 0) return false;
      state_ = State::hunt0;
      {
        const std::span<const std::uint8_t> td{work_.bytes.data() + 3, work_.size - 5};
        const std::uint16_t c = checksum(td);
        if (work_.bytes[work_.size - 2] != (c >> 8) || work_.bytes[work_.size - 1] != (c & 0xFF)) {
          ++bad_checksums_;
          return false;
        }
      }
      ++good_packets_;
      out = work_;
      return true;
  }
  return false;
}

void Writer::put(std::uint8_t v) {
  assert(n_ < buf_.size());
  buf_[n_++] = v;
}

bool Reader::cstr(char* out, std::size_t capacity) {
  std::size_t n = 0;
  while (pos_ < d_.size()) {
    const std::uint8_t c = d_[pos_++];
    if (c == 0) {
      if (capacity) out[std::min(n, capacity - 1)] = 0;
      return true;
    }
    if (n + 1 < capacity) out[n] = static_cast<char>(c);
    ++n;
  }
  if (capacity) out[std::min(n, capacity - 1)] = 0;
  return false;
}

bool Reader::u8(std::uint8_t& v) {
  if (remaining() < 1) return false;
  v = d_[pos_++];
  return true;
}
bool Reader::i8(std::int8_t& v) {
  std::uint8_t u = 0;
  if (!u8(u)) return false;
  v = static_cast<std::int8_t>(u);
  return true;
}
bool Reader::u16(std::uint16_t& v) {
  if (remaining() < 2) return false;
  v = static_cast<std::uint16_t>(d_[pos_] | (d_[pos_ + 1] << 8));
  pos_ += 2;
  return true;
}
bool Reader::i16(std::int16_t& v) {
  std::uint16_t u = 0;
  if (!u16(u)) return false;
  v = static_cast<std::int16_t>(u);
  return true;
}
bool Reader::u32(std::uint32_t& v) {
  std::uint16_t lo = 0, hi = 0;
  if (remaining() < 4) return false;
  u16(lo);
  u16(hi);
  v = lo | (static_cast<std::uint32_t>(hi) << 16);
  return true;
}

}  // namespace gd::arcos
