// Placement samplers (paper Sec. VI-B): an exact alias-table sampler and the
// paper's bounding-box rejection sampler (Eq. 2-3) for comparison.
#include "rsc/mesh/sampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rsc {
namespace {

// 53 random bits -> [0, 1). Written out rather than std::uniform_real_distribution
// so that a seed gives the same numbers with every standard library.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform01(std::mt19937& rng) {
  const std::uint64_t hi = static_cast<std::uint32_t>(rng());
  const std::uint64_t lo = static_cast<std::uint32_t>(rng());
  return static_cast<double>((hi << 21) | (lo >> 11)) * 0x1.0p-53;
}

// Index in [0, n) from u in [0, 1).
std::size_t indexOf(double u, std::size_t n) {
  return std::min(static_cast<std::size_t>(u * static_cast<double>(n)), n - 1);
}

double twiceArea(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

Eigen::Vector3d onPlane(const Eigen::Vector3d& plane, const Eigen::Vector2d& p) {
  return {p.x(), p.y(), plane.x() * p.x() + plane.y() * p.y() + plane.z()};
}

bool usable(const SupportRegion& r, double min_headroom) { return r.headroom >= min_headroom; }

}  // namespace

PlacementSampler::PlacementSampler(const std::vector<SupportRegion>& regions, double min_headroom) {
  region_area_.assign(regions.size(), 0.0);
  std::vector<double> weights;
  for (int r = 0; r < static_cast<int>(regions.size()); ++r) {
    if (!usable(regions[r], min_headroom)) continue;
    for (const auto& t : regions[r].triangles) {
      const double a = 0.5 * twiceArea(t[0], t[1], t[2]);
      if (!(a > 0.0)) continue;
      triangles_.push_back(Triangle{t[0], t[1] - t[0], t[2] - t[0], regions[r].plane, r});
      weights.push_back(a);
      region_area_[r] += a;
      total_area_ += a;
    }
  }
  // Vose's alias method: column i keeps itself with alias_prob_[i], otherwise
  // hands over to alias_[i]; every column carries 1/n of the mass.
  const std::size_t n = weights.size();
  alias_prob_.assign(n, 1.0);
  alias_.resize(n);
  std::vector<double> scaled(n);
  std::vector<int> small, large;
  for (std::size_t i = 0; i < n; ++i) {
    alias_[i] = static_cast<int>(i);
    scaled[i] = weights[i] * static_cast<double>(n) / total_area_;
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<int>(i));
  }
  while (!small.empty() && !large.empty()) {
    const int l = small.back();
    small.pop_back();
    const int g = large.back();
    large.pop_back();
    alias_prob_[l] = scaled[l];
    alias_[l] = g;
    scaled[g] = (scaled[g] + scaled[l]) - 1.0;
    (scaled[g] < 1.0 ? small : large).push_back(g);
  }
  // Whatever is left is 1 up to rounding: keeps itself.
  for (int i : small) alias_prob_[i] = 1.0;
  for (int i : large) alias_prob_[i] = 1.0;
}

double PlacementSampler::regionProbability(int region) const {
  if (region < 0 || region >= static_cast<int>(region_area_.size()) || total_area_ <= 0.0) {
    return 0.0;
  }
  return region_area_[region] / total_area_;
}

template <class Rng>
PlacementSampler::Sample PlacementSampler::draw(Rng& rng) const {
  if (triangles_.empty()) throw std::logic_error("PlacementSampler::sample: no supporting area");
  std::size_t i = indexOf(uniform01(rng), triangles_.size());
  if (!(uniform01(rng) < alias_prob_[i])) i = static_cast<std::size_t>(alias_[i]);
  const Triangle& t = triangles_[i];
  // Square-root warp: uniform in the triangle from two uniforms.
  const double s = std::sqrt(uniform01(rng));
  const double r = uniform01(rng);
  const Eigen::Vector2d p = t.a + s * ((1.0 - r) * t.ab + r * t.ac);
  return Sample{t.region, onPlane(t.plane, p)};
}

PlacementSampler::Sample PlacementSampler::sample(std::mt19937_64& rng) const { return draw(rng); }
PlacementSampler::Sample PlacementSampler::sample(std::mt19937& rng) const { return draw(rng); }

RejectionSampler::RejectionSampler(const std::vector<SupportRegion>& regions, double min_headroom) {
  for (int r = 0; r < static_cast<int>(regions.size()); ++r) {
    if (!usable(regions[r], min_headroom)) continue;
    for (const auto& t : regions[r].triangles) {
      const double a = 0.5 * twiceArea(t[0], t[1], t[2]);
      if (!(a > 0.0)) continue;
      Triangle tri;
      tri.v = t;
      tri.lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]);
      tri.size = t[0].cwiseMax(t[1]).cwiseMax(t[2]) - tri.lo;
      tri.plane = regions[r].plane;
      tri.region = r;
      // Eq. 2: each triangle contributes its bounding-box area to |S|.
      box_area_ += tri.size.x() * tri.size.y();
      cumulative_box_area_.push_back(box_area_);
      total_area_ += a;
      triangles_.push_back(tri);
    }
  }
}

template <class Rng>
std::optional<RejectionSampler::Sample> RejectionSampler::attempt(Rng& rng) const {
  if (triangles_.empty()) throw std::logic_error("RejectionSampler: no supporting area");
  // Eq. 3: a triangle by its boxed share of |S|, then a point uniform in its box.
  const double u = uniform01(rng) * box_area_;
  std::size_t i = static_cast<std::size_t>(
      std::upper_bound(cumulative_box_area_.begin(), cumulative_box_area_.end(), u) -
      cumulative_box_area_.begin());
  i = std::min(i, triangles_.size() - 1);
  const Triangle& t = triangles_[i];
  const double x = uniform01(rng);
  const double y = uniform01(rng);
  const Eigen::Vector2d p = t.lo + Eigen::Vector2d(x * t.size.x(), y * t.size.y());
  // Counter-clockwise triangle: inside when left of every edge.
  if (twiceArea(t.v[0], t.v[1], p) < 0.0 || twiceArea(t.v[1], t.v[2], p) < 0.0 ||
      twiceArea(t.v[2], t.v[0], p) < 0.0) {
    return std::nullopt;
  }
  return Sample{t.region, onPlane(t.plane, p)};
}

std::optional<RejectionSampler::Sample> RejectionSampler::tryOnce(std::mt19937_64& rng) const {
  return attempt(rng);
}
std::optional<RejectionSampler::Sample> RejectionSampler::tryOnce(std::mt19937& rng) const {
  return attempt(rng);
}

RejectionSampler::Sample RejectionSampler::sample(std::mt19937_64& rng,
                                                  std::int64_t* attempts) const {
  std::int64_t n = 0;
  for (;;) {
    ++n;
    if (auto s = attempt(rng)) {
      if (attempts) *attempts = n;
      return *s;
    }
  }
}

RejectionSampler::Sample RejectionSampler::sample(std::mt19937& rng, std::int64_t* attempts) const {
  std::int64_t n = 0;
  for (;;) {
    ++n;
    if (auto s = attempt(rng)) {
      if (attempts) *attempts = n;
      return *s;
    }
  }
}

}  // namespace rsc
