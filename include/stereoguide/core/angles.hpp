#pragma once
// The one place for π and degree conversion. Radians inside the library; degrees only where a
// name says so (`yaw_deg`, docs/conventions.md "Units").
#include <numbers>

namespace stereoguide {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = kPi / 180.0;  // one degree in radians: `30 * kDeg`

constexpr double to_radians(double degrees) { return degrees * kDeg; }
constexpr double to_degrees(double radians) { return radians / kDeg; }

}  // namespace stereoguide
