// \brief Mathematical constants shared by the scene format, the shapes, the time-step limits and
// the tools (C++17 has no std::numbers).
#pragma once

namespace bubblesim {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace bubblesim
