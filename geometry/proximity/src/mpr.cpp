// mpr.h: libccd's MPR with one configuration.
#include "rsc/proximity/mpr.h"

#include <ccd/ccd.h>
#include <ccd/vec3.h>

#include <algorithm>
#include <type_traits>

namespace rsc::mpr {
namespace {

static_assert(std::is_same_v<ccd_real_t, double>, "libccd must be built with double precision");

void supportOf(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* s = static_cast<const Shape*>(obj);
  s->support(s->data, dir->v, out->v);
}

void centerOf(const void* obj, ccd_vec3_t* out) {
  const auto* s = static_cast<const Shape*>(obj);
  s->center(s->data, out->v);
}

// The MPR tolerance is far below libccd's default (1e-4), which misses
// shallow overlaps (1e-5 m).
ccd_t config() {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = supportOf;
  ccd.support2 = supportOf;
  ccd.center1 = centerOf;
  ccd.center2 = centerOf;
  ccd.mpr_tolerance = 1e-10;
  ccd.max_iterations = 200;
  return ccd;
}

}  // namespace

bool intersect(const Shape& a, const Shape& b) {
  const ccd_t ccd = config();
  return ccdMPRIntersect(&a, &b, &ccd) != 0;
}

double penetration(const Shape& a, const Shape& b) {
  const ccd_t ccd = config();
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  if (ccdMPRPenetration(&a, &b, &ccd, &depth, &dir, &pos) != 0) return 0.0;
  return std::max(0.0, static_cast<double>(depth));
}

}  // namespace rsc::mpr
