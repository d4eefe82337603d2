#pragma once
// The side of the track, of a wheel and of its rail: one type across the layers (docs/conventions.md: left is +y).

namespace wheelset::core {

enum class Side : int { left = 0, right = 1 };
/// +1 for the left, -1 for the right: the sign of y towards that side's flange.
constexpr double side_sign(Side s) { return s == Side::left ? 1.0 : -1.0; }
constexpr int index(Side s) { return static_cast<int>(s); }
constexpr Side side_of(int wheel) { return wheel == 0 ? Side::left : Side::right; }
constexpr Side other(Side s) { return s == Side::left ? Side::right : Side::left; }
constexpr const char* to_string(Side s) { return s == Side::left ? "left" : "right"; }

}  // namespace wheelset::core
