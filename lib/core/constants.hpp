// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Mathematical constants shared by every module (C++17 has no std::numbers), and the formulas
// on them that several modules need.
namespace tomodem {

inline constexpr double pi = 3.14159265358979323846;

inline constexpr double degrees_to_radians(double degrees) {
    return degrees * pi / 180.0;
}

inline constexpr double radians_to_degrees(double radians) {
    return radians * 180.0 / pi;
}

inline constexpr double sphere_volume(double radius) {
    return 4.0 / 3.0 * pi * radius * radius * radius;
}

} // namespace tomodem
