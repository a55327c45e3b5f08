#include <algorithm>
#include <cmath>

#include <ancf/model/model_spec.h>

namespace ancf {

Eigen::Vector3d TimeFunction::operator()(double t) const {
  constexpr double kTwoPi = 6.283185307179586;
  switch (type) {
    case Type::kConstant: return {value, 0, 0};
    case Type::kRamp: return {rate * t, rate, 0};
    case Type::kSpinUp: {
      if (t >= time) return {speed * (t - time / 2), speed, 0};
      const double w = kTwoPi / time, k = speed / time;
      return {k * (t * t / 2 + (std::cos(w * t) - 1) / (w * w)), k * (t - std::sin(w * t) / w),
              k * (1 - std::cos(w * t))};
    }
    case Type::kHarmonic: {
      const double p = frequency * t + phase;
      return {amplitude * std::sin(p), amplitude * frequency * std::cos(p),
              -amplitude * frequency * frequency * std::sin(p)};
    }
    case Type::kTable: {
      if (t <= points.front().x()) return {points.front().y(), 0, 0};
      if (t >= points.back().x()) return {points.back().y(), 0, 0};
      const auto next = std::upper_bound(points.begin(), points.end(), t,
                                         [](double time, const Eigen::Vector2d& p) { return time < p.x(); });
      const Eigen::Vector2d a = *(next - 1), b = *next;
      const double slope = (b.y() - a.y()) / (b.x() - a.x());
      return {a.y() + slope * (t - a.x()), slope, 0};
    }
    case Type::kCustom: return custom(t);
  }
  return {0, 0, 0};
}

}  // namespace ancf
