#pragma once
// Placement-point samplers over support regions (paper Sec. VI-B).
//
// PlacementSampler draws a point exactly uniformly over the union of the
// regions' area: a triangle of the regions' constrained triangulations is
// chosen by area through an alias table (Walker/Vose, O(1)), then a point in it
// by the square-root warp. No rejection, so every draw costs the same.
//
// RejectionSampler is the paper's scheme (Eq. 2-3), kept for comparison: a
// triangle is chosen by the area of its axis-aligned bounding box, a point is
// drawn uniformly in that box and rejected when it is outside the triangle.
// Accepted points are uniform over the same area; the expected number of
// attempts per sample is boxArea() / totalArea().
//
// Both are immutable after construction and may be shared between threads;
// each caller brings its own generator. Random bits are turned into numbers by
// the samplers themselves (not by std distributions, whose output differs
// between standard libraries), so a seed gives the same samples everywhere.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "rsc/mesh/support_region.h"

namespace rsc {

struct SupportSample {
  int region = -1;                                // index into the regions given at construction
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // on the region's plane
};

class PlacementSampler {
 public:
  using Sample = SupportSample;

  // Uses the regions whose headroom is at least min_headroom (e.g. the height
  // of the object to be placed); the regions are not kept, only their triangles.
  explicit PlacementSampler(const std::vector<SupportRegion>& regions, double min_headroom = 0.0);

  bool empty() const { return triangles_.empty(); }
  // Total area of the regions used (sum of their triangles' areas).
  double totalArea() const { return total_area_; }
  // Probability that a sample falls in region r (its share of totalArea()).
  double regionProbability(int region) const;
  int numTriangles() const { return static_cast<int>(triangles_.size()); }

  // Throws std::logic_error when empty().
  Sample sample(std::mt19937_64& rng) const;
  Sample sample(std::mt19937& rng) const;

 private:
  struct Triangle {
    Eigen::Vector2d a, ab, ac;  // corner and edges
    Eigen::Vector3d plane;      // the region's plane, see SupportRegion::plane
    int region;
  };
  template <class Rng>
  Sample draw(Rng& rng) const;

  std::vector<Triangle> triangles_;
  std::vector<double> alias_prob_;  // Vose: keep column i with this probability...
  std::vector<int> alias_;          // ...else take alias_[i]
  std::vector<double> region_area_;
  double total_area_ = 0.0;
};

class RejectionSampler {
 public:
  using Sample = SupportSample;

  // The same triangles as PlacementSampler (the regions' triangulations).
  explicit RejectionSampler(const std::vector<SupportRegion>& regions, double min_headroom = 0.0);

  bool empty() const { return triangles_.empty(); }
  double totalArea() const { return total_area_; }
  // |S| of Eq. 2: the summed bounding-box areas.
  double boxArea() const { return box_area_; }
  // Probability that one attempt is accepted: totalArea() / boxArea().
  double acceptanceRate() const { return box_area_ > 0.0 ? total_area_ / box_area_ : 0.0; }
  int numTriangles() const { return static_cast<int>(triangles_.size()); }

  // One attempt (Eq. 3): nullopt when the point falls outside its triangle.
  // Throw std::logic_error when empty().
  std::optional<Sample> tryOnce(std::mt19937_64& rng) const;
  std::optional<Sample> tryOnce(std::mt19937& rng) const;
  // Attempts until one is accepted; *attempts (if given) receives how many it took.
  Sample sample(std::mt19937_64& rng, std::int64_t* attempts = nullptr) const;
  Sample sample(std::mt19937& rng, std::int64_t* attempts = nullptr) const;

 private:
  struct Triangle {
    std::array<Eigen::Vector2d, 3> v;
    Eigen::Vector2d lo, size;  // bounding box
    Eigen::Vector3d plane;
    int region;
  };
  template <class Rng>
  std::optional<Sample> attempt(Rng& rng) const;

  std::vector<Triangle> triangles_;
  std::vector<double> cumulative_box_area_;  // inclusive prefix sums
  double total_area_ = 0.0;
  double box_area_ = 0.0;
};

}  // namespace rsc
