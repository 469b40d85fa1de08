#include "controllers/control/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::control {

Cubic::Cubic(double from, double to, double start_time, double duration)
    : a_(from), b_(to), t0_(start_time), dt_(duration) {
  HHV_THROW_UNLESS(std::isfinite(from) && std::isfinite(to) && std::isfinite(start_time),
                   "cubic: from, to and start_time must be finite");
  HHV_THROW_UNLESS(std::isfinite(duration) && duration > 0.0,
                   "cubic: duration = " + format_number(duration) + " s must be > 0");
}

double Cubic::fraction(double t) const noexcept { return std::clamp((t - t0_) / dt_, 0.0, 1.0); }

double Cubic::value(double t) const noexcept {
  const double s = fraction(t);
  return b_ + (a_ - b_) * (1.0 - s * s * (3.0 - 2.0 * s));
}

double Cubic::derivative(double t) const noexcept {
  const double s = fraction(t);
  return 6.0 * (b_ - a_) * s * (1.0 - s) / dt_;
}

RateLimiter::RateLimiter(double max_rate, double tracking_time) : k_(max_rate), t_(tracking_time) {
  HHV_THROW_UNLESS(std::isfinite(max_rate) && max_rate > 0.0,
                   "rate limiter: max_rate = " + format_number(max_rate) + " must be > 0");
  HHV_THROW_UNLESS(std::isfinite(tracking_time) && tracking_time > 0.0,
                   "rate limiter: tracking_time = " + format_number(tracking_time) + " s must be > 0");
}

double RateLimiter::step(double input, double dt) noexcept {
  HHV_ASSERT(dt > 0.0);
  const double reach = k_ * dt;
  y_ += std::clamp(input - y_, -reach, reach);
  return y_;
}

double RateLimiter::derivative(double output, double input) const noexcept {
  return std::clamp((input - output) / t_, -k_, k_);
}

}  // namespace hhv::control
