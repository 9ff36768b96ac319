// Minimal 3-vector for the simulator's geometry (double for optics, float for the per-pixel tables).
#pragma once
#include <cmath>

namespace gd::sim {

template <class T>
struct V3 {
  T x = 0, y = 0, z = 0;
  constexpr V3 operator+(const V3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr V3 operator*(T s) const { return {x * s, y * s, z * s}; }
  constexpr V3 operator-() const { return {-x, -y, -z}; }
  constexpr T dot(const V3& o) const { return x * o.x + y * o.y + z * o.z; }
  constexpr V3 cross(const V3& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
  T norm() const { return std::sqrt(dot(*this)); }
  V3 normalized() const { const T n = norm(); return {x / n, y / n, z / n}; }
};
using Vec3 = V3<double>;
using Vec3f = V3<float>;

}  // namespace gd::sim
