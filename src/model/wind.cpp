// The wind field (include/deconflict/model/wind.hpp): a constant plus piecewise-linear gusts, and their exact integral.
#include <deconflict/model/wind.hpp>

#include <cmath>
#include <string>
#include <utility>

namespace deconflict::model {

WindField::WindField(const Vec3& constant_mps, double step_s, std::vector<Vec3> gust_knots_mps)
    : constant_(constant_mps), step_s_(step_s), knots_(std::move(gust_knots_mps)) {
  constexpr const char* kFn = "WindField::WindField";
  requireFinite(kFn, "constant_mps", constant_);
  if (!knots_.empty()) {
    requireFinite(kFn, "step_s", step_s_);
    if (!(step_s_ > 0.0)) detail::throwPrecondition(kFn, "step_s = " + detail::str(step_s_) + " must be > 0");
  }
  cumulative_.resize(knots_.size());
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    requireFinite(kFn, "gust_knots_mps[]", knots_[k]);
    if (k > 0) sum += 0.5 * step_s_ * (knots_[k - 1] + knots_[k]);  // trapezoid: exact for a linear segment
    cumulative_[k] = sum;
  }
  calm_ = constant_.isZero(0.0) && knots_.empty();
}

Vec3 WindField::velocityAt(double t_s) const noexcept {
  if (knots_.empty()) return constant_;
  const double u = t_s / step_s_;
  if (!(u > 0.0)) return constant_ + knots_.front();
  const double k = std::floor(u);
  if (k >= static_cast<double>(knots_.size() - 1)) return constant_ + knots_.back();
  const auto i = static_cast<std::size_t>(k);
  const double f = u - k;
  return constant_ + knots_[i] + f * (knots_[i + 1] - knots_[i]);
}

Vec3 WindField::displacementAt(double t_s) const noexcept {
  if (knots_.empty()) return constant_ * t_s;
  const double u = t_s / step_s_;
  if (!(u > 0.0)) return (constant_ + knots_.front()) * t_s;
  const double k = std::floor(u);
  const std::size_t last = knots_.size() - 1;
  if (k >= static_cast<double>(last)) {
    const double beyond = t_s - static_cast<double>(last) * step_s_;
    return constant_ * t_s + cumulative_[last] + beyond * knots_[last];
  }
  const auto i = static_cast<std::size_t>(k);
  const double s = t_s - k * step_s_;
  // The integral of the linear segment from its knot to s.
  return constant_ * t_s + cumulative_[i] + s * knots_[i] + (0.5 * s * s / step_s_) * (knots_[i + 1] - knots_[i]);
}

void WindField::carry(double t_s, Vec3& position_m, Vec3& velocity_mps) const noexcept {
  position_m += displacementAt(t_s);
  velocity_mps += velocityAt(t_s);
}

}  // namespace deconflict::model
