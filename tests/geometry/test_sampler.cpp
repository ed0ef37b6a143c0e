// Placement samplers: the alias-table sampler and the paper's rejection
// sampler (Eq. 2-3) must both be uniform over the supporting area. Checked by
// seeded chi-square tests over regions and over a grid of cells, with the
// expected counts computed from the region polygons (not from the triangles
// the samplers use).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <stdexcept>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/mesh/sampler.h"
#include "rsc/surfaces/support.h"
#include "test_support.h"

// Under -DRSC_SANITIZE=ON, UBSan's vptr check rejects downcasts inside CGAL's
// arrangements, which the support-surface code uses (a known false positive;
// tests/data/support/ubsan.supp). The runtime reads this hook; otherwise unused.
extern "C" const char* __ubsan_default_options() {
  return "suppressions=" RSC_TEST_DATA_DIR "/support/ubsan.supp";
}

namespace rsc {
namespace {

constexpr int kSamples = 100000;

TriangleMesh box(const Eigen::Vector3d& size, const Eigen::Vector3d& c) {
  Pose X = Pose::Identity();
  X.translation() = c;
  return makeBox(size).transformed(X);
}

// A room: a floor, a table with a box on it, a bookshelf and a drum (a
// cylinder with a smaller one on it): regions of many sizes and heights,
// with holes, stacked above each other.
std::vector<SupportRegion> roomRegions() {
  std::vector<TriangleMesh> statics;
  statics.push_back(box({3, 3, 0.1}, {0, 0, -0.05}));
  TriangleMesh table = box({1.2, 0.8, 0.04}, {-0.6, 0.6, 0.73});
  for (double x : {-1.175, -0.025}) {
    for (double y : {0.225, 0.975}) table.append(box({0.05, 0.05, 0.71}, {x, y, 0.355}));
  }
  statics.push_back(table);
  statics.push_back(box({0.2, 0.3, 0.2}, {-0.5, 0.5, 0.85}));
  TriangleMesh shelf;
  shelf.append(box({0.02, 0.3, 1.2}, {0.39, -0.8, 0.6}));
  shelf.append(box({0.02, 0.3, 1.2}, {1.21, -0.8, 0.6}));
  for (double z : {0.0, 0.4, 0.8}) shelf.append(box({0.8, 0.3, 0.02}, {0.8, -0.8, z + 0.01}));
  shelf.append(box({0.84, 0.3, 0.02}, {0.8, -0.8, 1.21}));
  statics.push_back(shelf);
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(0.8, 0.8, 0.25);
  statics.push_back(makeCylinder(0.4, 0.5, 40).transformed(X));
  X.translation() = Eigen::Vector3d(0.9, 0.8, 0.6);
  statics.push_back(makeCylinder(0.1, 0.2, 24).transformed(X));
  return extractSupportRegions(statics);
}

// Upper chi-square quantile (Wilson-Hilferty), for significance 1e-3.
double chiSquareCritical(int dof) {
  const double k = dof, z = 3.0902;
  const double c = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * c * c * c;
}

struct ChiSquare {
  double statistic = 0.0;
  int dof = 0;
};

// Goodness of fit; bins expecting fewer than 5 are pooled into one.
ChiSquare goodnessOfFit(const std::vector<double>& observed, const std::vector<double>& expected) {
  ChiSquare c;
  double pooled_o = 0.0, pooled_e = 0.0;
  int bins = 0;
  for (std::size_t i = 0; i < observed.size(); ++i) {
    if (expected[i] < 5.0) {
      pooled_o += observed[i];
      pooled_e += expected[i];
      continue;
    }
    c.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++bins;
  }
  if (pooled_e >= 5.0) {
    c.statistic += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++bins;
  } else {
    EXPECT_LT(pooled_o, 20.0) << "samples where almost none are expected";
  }
  c.dof = bins - 1;
  return c;
}

// Two samples of equal size from the same distribution?
ChiSquare homogeneity(const std::vector<double>& a, const std::vector<double>& b) {
  ChiSquare c;
  int bins = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] + b[i] < 10.0) continue;
    c.statistic += (a[i] - b[i]) * (a[i] - b[i]) / (a[i] + b[i]);
    ++bins;
  }
  c.dof = bins - 1;
  return c;
}

// Area of ring ∩ [lo, hi] (signed as the ring), by Sutherland-Hodgman: the
// clipped polygon may have degenerate edges, but its area is right even for a
// non-convex ring.
double clippedRingArea(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& lo,
                       const Eigen::Vector2d& hi) {
  std::vector<Eigen::Vector2d> poly = ring;
  for (int axis = 0; axis < 2; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? lo[axis] : hi[axis];
      auto inside = [&](const Eigen::Vector2d& p) {
        return side == 0 ? p[axis] >= bound : p[axis] <= bound;
      };
      std::vector<Eigen::Vector2d> out;
      for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        const Eigen::Vector2d& p = poly[i];
        const Eigen::Vector2d& q = poly[(i + 1) % n];
        if (inside(p)) out.push_back(p);
        if (inside(p) != inside(q)) {
          const double t = (bound - p[axis]) / (q[axis] - p[axis]);
          out.push_back(p + t * (q - p));
        }
      }
      poly = out;
      if (poly.empty()) return 0.0;
    }
  }
  double twice = 0.0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    twice += poly[i].x() * poly[(i + 1) % n].y() - poly[i].y() * poly[(i + 1) % n].x();
  }
  return 0.5 * twice;
}

double regionCellArea(const SupportRegion& r, const Eigen::Vector2d& lo,
                      const Eigen::Vector2d& hi) {
  double a = 0.0;
  for (const Polygon2& p : r.polygons) {
    a += clippedRingArea(p.outer, lo, hi);
    for (const auto& h : p.holes) a += clippedRingArea(h, lo, hi);
  }
  return a;
}

// Histograms over regions and over (region, grid cell).
struct Grid {
  Eigen::Vector2d lo{-1.5, -1.5};
  double cell = 0.25;
  int n = 12;
  int cellOf(const Eigen::Vector3d& p) const {
    const int i = std::clamp(static_cast<int>(std::floor((p.x() - lo.x()) / cell)), 0, n - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y() - lo.y()) / cell)), 0, n - 1);
    return i * n + j;
  }
  std::vector<double> expected(const std::vector<SupportRegion>& regions, double total,
                               double samples) const {
    std::vector<double> e(regions.size() * n * n, 0.0);
    for (std::size_t r = 0; r < regions.size(); ++r) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const Eigen::Vector2d a = lo + cell * Eigen::Vector2d(i, j);
          const double area = regionCellArea(regions[r], a, a + Eigen::Vector2d(cell, cell));
          e[(r * n + i) * n + j] = samples * area / total;
        }
      }
    }
    return e;
  }
};

template <class Draw>
void histogram(const std::vector<SupportRegion>& regions, const Grid& grid, Draw draw,
               std::vector<double>& by_region, std::vector<double>& by_cell) {
  by_region.assign(regions.size(), 0.0);
  by_cell.assign(regions.size() * grid.n * grid.n, 0.0);
  for (int s = 0; s < kSamples; ++s) {
    const SupportSample x = draw();
    ASSERT_GE(x.region, 0);
    ASSERT_LT(x.region, static_cast<int>(regions.size()));
    by_region[x.region] += 1;
    by_cell[x.region * grid.n * grid.n + grid.cellOf(x.p_W)] += 1;
  }
}

double totalArea(const std::vector<SupportRegion>& regions) {
  double a = 0.0;
  for (const auto& r : regions) a += r.area;
  return a;
}

TEST(PlacementSampler, RoomSceneHasManyRegions) {
  const auto regions = roomRegions();
  // floor (open, under the table) + table + box + 3 boards + shelf top + drum + small drum.
  EXPECT_EQ(regions.size(), 10u);
}

TEST(PlacementSampler, UniformOverRegionsAndCells) {
  const auto regions = roomRegions();
  ASSERT_GE(regions.size(), 5u);
  const PlacementSampler sampler(regions);
  const double total = totalArea(regions);
  EXPECT_NEAR(sampler.totalArea(), total, 1e-9 * total);
  const std::uint64_t seed = 20240611;
  std::mt19937_64 rng(seed);
  Grid grid;
  std::vector<double> by_region, by_cell;
  histogram(
      regions, grid, [&] { return sampler.sample(rng); }, by_region, by_cell);

  std::vector<double> expected_region;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    expected_region.push_back(kSamples * regions[r].area / total);
    EXPECT_NEAR(sampler.regionProbability(static_cast<int>(r)), regions[r].area / total, 1e-9);
  }
  const ChiSquare over_regions = goodnessOfFit(by_region, expected_region);
  EXPECT_LT(over_regions.statistic, chiSquareCritical(over_regions.dof))
      << "seed " << seed << ", dof " << over_regions.dof;
  const ChiSquare over_cells = goodnessOfFit(by_cell, grid.expected(regions, total, kSamples));
  EXPECT_GT(over_cells.dof, 50);
  EXPECT_LT(over_cells.statistic, chiSquareCritical(over_cells.dof))
      << "seed " << seed << ", dof " << over_cells.dof;
}

TEST(PlacementSampler, SamplesLieOnTheirRegion) {
  const auto regions = roomRegions();
  const PlacementSampler sampler(regions);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const auto s = sampler.sample(rng);
    const SupportRegion& r = regions[s.region];
    EXPECT_TRUE(regionContains(r, s.p_W.head<2>())) << "seed 3, sample " << i;
    EXPECT_EQ(s.p_W.z(), r.heightAt(s.p_W.head<2>()));
  }
}

TEST(PlacementSampler, AliasTableMatchesVeryUnequalTriangles) {
  // One triangle per region, areas spread over two orders of magnitude.
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> size(0.1, 1.0);
  std::vector<SupportRegion> regions(40);
  double total = 0.0;
  for (int r = 0; r < 40; ++r) {
    const double s = size(gen) * (r % 4 == 0 ? 10.0 : 1.0);
    regions[r].height = r;
    regions[r].plane = Eigen::Vector3d(0, 0, r);
    regions[r].triangles.push_back(
        {Eigen::Vector2d(0, 0), Eigen::Vector2d(s, 0), Eigen::Vector2d(0, s)});
    regions[r].area = 0.5 * s * s;
    total += regions[r].area;
  }
  const PlacementSampler sampler(regions);
  EXPECT_NEAR(sampler.totalArea(), total, 1e-12 * total);
  const std::uint32_t seed = 99;
  std::mt19937 rng(seed);  // the 32-bit generator overload
  std::vector<double> counts(regions.size(), 0.0), expected(regions.size());
  for (int i = 0; i < kSamples; ++i) {
    const auto s = sampler.sample(rng);
    counts[s.region] += 1;
    EXPECT_EQ(s.p_W.z(), s.region);
  }
  for (std::size_t r = 0; r < regions.size(); ++r) expected[r] = kSamples * regions[r].area / total;
  const ChiSquare c = goodnessOfFit(counts, expected);
  EXPECT_GE(c.dof, 30);  // the smallest triangles expect fewer than 5 and are pooled
  EXPECT_LT(c.statistic, chiSquareCritical(c.dof)) << "seed " << seed;
}

TEST(PlacementSampler, SameSeedSameSamples) {
  const auto regions = roomRegions();
  const PlacementSampler sampler(regions);
  std::mt19937_64 a(5), b(5);
  for (int i = 0; i < 100; ++i) {
    const auto x = sampler.sample(a), y = sampler.sample(b);
    EXPECT_EQ(x.region, y.region);
    EXPECT_EQ(x.p_W, y.p_W);
  }
}

TEST(PlacementSampler, MinHeadroomLeavesLowRegionsOut) {
  const auto regions = roomRegions();
  const double need = 0.5;
  const PlacementSampler sampler(regions, need);
  double want = 0.0;
  for (const auto& r : regions) want += r.headroom >= need ? r.area : 0.0;
  EXPECT_NEAR(sampler.totalArea(), want, 1e-9 * want);
  bool some_left_out = false;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (regions[r].headroom < need) {
      some_left_out = true;
      EXPECT_EQ(sampler.regionProbability(static_cast<int>(r)), 0.0);
    }
  }
  EXPECT_TRUE(some_left_out);  // the lower shelf boards
  std::mt19937_64 rng(8);
  for (int i = 0; i < 5000; ++i) {
    EXPECT_GE(regions[sampler.sample(rng).region].headroom, need) << "seed 8, sample " << i;
  }
}

TEST(PlacementSampler, EmptyThrowsOnSample) {
  const PlacementSampler sampler({});
  EXPECT_TRUE(sampler.empty());
  EXPECT_EQ(sampler.totalArea(), 0.0);
  std::mt19937_64 rng(1);
  EXPECT_THROW(sampler.sample(rng), std::logic_error);
  const RejectionSampler rejection({});
  EXPECT_TRUE(rejection.empty());
  EXPECT_THROW(rejection.sample(rng), std::logic_error);
}

TEST(RejectionSampler, PaperSchemeGivesTheSameDistribution) {
  const auto regions = roomRegions();
  const double total = totalArea(regions);
  const RejectionSampler rejection(regions);
  const PlacementSampler exact(regions);
  EXPECT_NEAR(rejection.totalArea(), total, 1e-9 * total);
  EXPECT_GT(rejection.boxArea(), rejection.totalArea());
  const std::uint64_t seed = 77;
  std::mt19937_64 rng(seed);
  Grid grid;
  std::int64_t attempts_sum = 0;
  std::vector<double> by_region, by_cell;
  histogram(
      regions, grid,
      [&] {
        std::int64_t attempts = 0;
        const auto s = rejection.sample(rng, &attempts);
        EXPECT_GE(attempts, 1);
        attempts_sum += attempts;
        return s;
      },
      by_region, by_cell);

  std::vector<double> expected_region;
  for (const auto& r : regions) expected_region.push_back(kSamples * r.area / total);
  const ChiSquare over_regions = goodnessOfFit(by_region, expected_region);
  EXPECT_LT(over_regions.statistic, chiSquareCritical(over_regions.dof)) << "seed " << seed;
  const ChiSquare over_cells = goodnessOfFit(by_cell, grid.expected(regions, total, kSamples));
  EXPECT_LT(over_cells.statistic, chiSquareCritical(over_cells.dof)) << "seed " << seed;

  // Against the alias sampler directly.
  std::vector<double> exact_region, exact_cell;
  std::mt19937_64 rng2(seed + 1);
  histogram(
      regions, grid, [&] { return exact.sample(rng2); }, exact_region, exact_cell);
  const ChiSquare two = homogeneity(by_cell, exact_cell);
  EXPECT_LT(two.statistic, chiSquareCritical(two.dof)) << "seeds " << seed << ", " << seed + 1;

  // Attempts are geometric with success probability acceptanceRate().
  const double p = rejection.acceptanceRate();
  EXPECT_NEAR(p, total / rejection.boxArea(), 1e-12);
  const double mean = static_cast<double>(attempts_sum) / kSamples;
  const double se = std::sqrt((1.0 - p) / (p * p) / kSamples);
  EXPECT_NEAR(mean, 1.0 / p, 5.0 * se) << "seed " << seed;
}

TEST(RejectionSampler, RightTriangleAcceptsHalfTheAttempts) {
  std::vector<SupportRegion> regions(1);
  regions[0].triangles.push_back(
      {Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0), Eigen::Vector2d(0, 1)});
  regions[0].area = 1.0;
  const RejectionSampler sampler(regions);
  EXPECT_DOUBLE_EQ(sampler.boxArea(), 2.0);
  EXPECT_DOUBLE_EQ(sampler.acceptanceRate(), 0.5);
  std::mt19937 rng(4);
  int accepted = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    if (auto s = sampler.tryOnce(rng)) {
      ++accepted;
      EXPECT_LE(s->p_W.x() / 2 + s->p_W.y(), 1.0 + 1e-12);
    }
  }
  // Binomial(n, 1/2): 5 standard deviations.
  EXPECT_NEAR(accepted, n / 2, 5 * std::sqrt(n * 0.25)) << "seed 4";
}

}  // namespace
}  // namespace rsc
