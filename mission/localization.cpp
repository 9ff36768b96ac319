// Eqs 4.1 and 4.2, derived.
#include "localization.hpp"

#include <cmath>

namespace gd::mission {

double wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

double heading_from_curb(double taught_heading, double taught_curb, double measured_curb) {
  return wrap_angle(taught_heading - (measured_curb - taught_curb));
}

Vec2 position_from_landmark(const Vec2& c, const Vec2& l, double h) {
  const double ch = std::cos(h), sh = std::sin(h);
  return {c.x - (ch * l.x - sh * l.y), c.y - (sh * l.x + ch * l.y)};
}

}  // namespace gd::mission
