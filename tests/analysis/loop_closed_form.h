// Closed forms shared by the looping-clip tests (test_loop*.cpp).
#pragma once
#include <cmath>

namespace loop_test {

constexpr double kPi = 3.14159265358979323846;

// |H(f)|^2 of the single pass of filtfilt's design (Winter-corrected
// 2nd-order Butterworth by the bilinear transform, pre-warped): the
// magnitude of 1 / (s^2 + sqrt(2) s + 1) at s = j tan(w/2) / K is
// 1 / sqrt(1 + (tan(w/2) / K)^4), K = tan(pi fc / fs) / (sqrt(2) - 1)^(1/4).
// filtfilt applies it twice: gain G = 1 / (1 + (tan(w/2) / K)^4).
inline double double_pass_gain(double f, double fc, double fs) {
  const double k = std::tan(kPi * fc / fs) / std::pow(std::sqrt(2.0) - 1.0, 0.25);
  const double u = std::tan(kPi * f / fs) / k;
  return 1.0 / (1.0 + u * u * u * u);
}

}  // namespace loop_test
