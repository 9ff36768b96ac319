// A vector with its capacity in the type: storage inline, no heap, push_back refuses when full.
#pragma once
#include <array>
#include <cassert>
#include <cstddef>
#include <span>

namespace gd::mission {

template <typename T, std::size_t N>
class FixedVector {
 public:
  static constexpr std::size_t kCapacity = N;
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  bool full() const { return n_ == N; }
  // False (and nothing changes) when full: the caller reports the capacity fault.
  [[nodiscard]] bool push_back(const T& v) {
    if (n_ == N) return false;
    a_[n_++] = v;
    return true;
  }
  void clear() { n_ = 0; }
  void pop_back() { assert(n_ > 0); --n_; }
  T& operator[](std::size_t i) { assert(i < n_); return a_[i]; }
  const T& operator[](std::size_t i) const { assert(i < n_); return a_[i]; }
  T& back() { assert(n_ > 0); return a_[n_ - 1]; }
  const T& back() const { assert(n_ > 0); return a_[n_ - 1]; }
  T* begin() { return a_.data(); }
  T* end() { return a_.data() + n_; }
  const T* begin() const { return a_.data(); }
  const T* end() const { return a_.data() + n_; }
  std::span<const T> span() const { return {a_.data(), n_}; }

 private:
  std::array<T, N> a_{};
  std::size_t n_ = 0;
};

}  // namespace gd::mission
