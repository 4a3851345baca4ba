#include "hydrofrac/core/strength_disorder.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hf {

void validate(const StrengthDisorder& d) {
  if (!(d.mean > 0) || !std::isfinite(d.mean))
    throw std::invalid_argument("strength disorder: mean strength must be positive and finite");
  if (d.distribution == StrengthDistribution::uniform && !(d.delta >= 0 && d.delta < 1))
    throw std::invalid_argument("strength disorder: uniform spread delta must be in [0, 1)");
  if (d.distribution == StrengthDistribution::normal && !(d.sigma >= 0 && std::isfinite(d.sigma)))
    throw std::invalid_argument("strength disorder: normal sigma must be >= 0 and finite");
}

real StrengthRng::uniform01() { return static_cast<real>(g_() >> 11) * 0x1.0p-53; }

real StrengthRng::uniform(real lo, real hi) { return lo + (hi - lo) * uniform01(); }

real StrengthRng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  real u, v, s;
  do {
    u = 2 * uniform01() - 1;
    v = 2 * uniform01() - 1;
    s = u * u + v * v;
  } while (s >= 1 || s == 0);
  const real m = std::sqrt(-2 * std::log(s) / s);
  spare_ = v * m;
  has_spare_ = true;
  return u * m;
}

std::string StrengthRng::state() const {
  std::ostringstream os;
  os << g_ << ' ' << (has_spare_ ? 1 : 0) << ' ';
  os.precision(17);
  os << std::hexfloat << spare_;
  return os.str();
}

void StrengthRng::set_state(const std::string& s) {
  std::istringstream is(s);
  std::mt19937_64 g;
  int spare = 0;
  std::string sp;
  is >> g >> spare >> sp;
  if (is.fail() || (spare != 0 && spare != 1))
    throw std::invalid_argument("StrengthRng::set_state: malformed generator state");
  g_ = g;
  has_spare_ = spare == 1;
  spare_ = std::strtod(sp.c_str(), nullptr);
}

void assign_strengths(BondStore& bonds, const StrengthDisorder& d, StrengthRng& rng) {
  validate(d);
  for (index_t e = 0; e < bonds.size(); ++e) {
    real f;
    if (d.distribution == StrengthDistribution::uniform) {
      f = d.mean * (1 + d.delta * rng.uniform(-1, 1));
    } else {
      do f = d.mean + d.sigma * rng.normal();
      while (!(f > 0));
    }
    bonds.strength[e] = static_cast<float>(f);
  }
}

}  // namespace hf
