// The Pioneer 3-DX sonar ring: where each transducer sits and points, and a reading as a point.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

namespace gd::arcos {

struct SonarMount {
  double x_m, y_m, heading_deg;  // vehicle frame: x ahead, y left, from the centre of rotation
};

// The P3-DX's 16 transducers as its parameter file (ARIA p3dx-sh.p, SonarUnit lines, mm there) gives
// them: 0-7 the front array from left (+90 deg) to right (-90 deg), 8-15 the rear array.
inline constexpr std::array<SonarMount, 16> kP3dxSonars{{
    {0.069, 0.136, 90},    {0.114, 0.119, 50},    {0.148, 0.078, 30},    {0.166, 0.027, 10},
    {0.166, -0.027, -10},  {0.148, -0.078, -30},  {0.114, -0.119, -50},  {0.069, -0.136, -90},
    {-0.157, -0.136, -90}, {-0.203, -0.119, -130}, {-0.237, -0.078, -150}, {-0.255, -0.027, -170},
    {-0.255, 0.027, 170},  {-0.237, 0.078, 150},  {-0.203, 0.119, 130},  {-0.157, 0.136, 90},
}};
inline constexpr int kFrontSonars = 8;               // numbers 0-7
inline constexpr double kSonarMaxRangeM = 5.0;       // a reading this far (5000 mm) saw nothing
inline constexpr double kSonarHalfBeamDeg = 12.5;    // the Polaroid transducer's half cone, roughly
inline constexpr double kSonarHeightM = 0.19;        // the front array's height above the ground

// The echo as a point on the transducer's axis (the sonar cannot say where in its cone), vehicle frame.
inline void sonar_point(const SonarMount& m, double range_m, double& x_m, double& y_m) {
  const double a = m.heading_deg * 3.14159265358979323846 / 180;
  x_m = m.x_m + range_m * std::cos(a);
  y_m = m.y_m + range_m * std::sin(a);
}

}  // namespace gd::arcos
