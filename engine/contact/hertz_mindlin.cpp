#include "engine/contact/hertz_mindlin.hpp"

#include <cassert>
#include <numbers>

namespace aggfit {

double damping_ratio_from_restitution(double restitution) {
  assert(restitution > 0.0 && restitution <= 1.0);
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

}  // namespace aggfit
