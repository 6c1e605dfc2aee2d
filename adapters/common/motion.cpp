#include "plumb_io/motion.h"

#include <algorithm>
#include <cmath>

namespace plumb_io {

static std::string format_location(const std::string& file, size_t line,
                                   const std::string& message) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": " + message;
  return s;
}

InputError::InputError(std::string file, size_t line, const std::string& message)
    : std::runtime_error(format_location(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(message) {}

Quat slerp_along(const Quat& a, const Quat& b, double w) {
  const double d = std::clamp(a.coeffs().dot(b.coeffs()), -1.0, 1.0);
  const double theta = std::acos(d);
  const double s = std::sin(theta);
  Quat q;
  if (s < 1e-9) {
    q.coeffs() = (1 - w) * a.coeffs() + w * b.coeffs();
  } else {
    q.coeffs() = std::sin((1 - w) * theta) / s * a.coeffs() + std::sin(w * theta) / s * b.coeffs();
  }
  return q.normalized();
}

}  // namespace plumb_io
