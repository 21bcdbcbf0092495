// Angles: pi, degrees, and wrapping an angle into one period. One copy for every layer.
#pragma once

namespace tudp::sim {

// std::numbers::pi's value, written out: LibTorch's users build as C++17 under clang (policy/CMakeLists.txt)
inline constexpr double kPi = 3.141592653589793238462643383279502884;

inline constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
inline constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}

// `a` moved by whole periods into (lo, lo + period]. A yaw seen through a symmetry: (-pi, pi] for a
// full turn, (-pi/2, pi/2] for a two-finger hand (a half turn), (-pi/4, pi/4] for a square (a quarter)
inline double wrap_angle(double a, double lo, double period) {
  while (a <= lo) a += period;
  while (a > lo + period) a -= period;
  return a;
}
inline double wrap_pi(double a) {  // (-pi, pi]
  return wrap_angle(a, -kPi, 2 * kPi);
}
inline double wrap_half_turn(double a) {  // (-pi/2, pi/2]
  return wrap_angle(a, -kPi / 2, kPi);
}
inline double wrap_quarter_turn(double a) {  // (-pi/4, pi/4]
  return wrap_angle(a, -kPi / 4, kPi / 2);
}

}  // namespace tudp::sim
