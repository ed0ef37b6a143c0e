#include "rsc/scenegen/top_grasps.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rsc::shapes {

JawGripper pumaMobileGripper() {
  JawGripper g;
  g.opening = 0.08;
  g.finger_width = 0.025;
  g.finger_reach = 0.035;
  g.palm_offset = 0.035;
  g.palm_half = {0.065, 0.025};
  return g;
}

JawGripper pandaGripper(double finger) {
  JawGripper g;
  g.opening = 2.0 * finger;
  g.finger_width = 0.021;
  g.finger_reach = 0.0584 + 0.0538 - 0.1034;
  g.palm_offset = 0.1034 - 0.0660;
  // Tool x is the hand's y.
  g.palm_half = {0.104, 0.0316};
  return g;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A convex polygon clipped by half-spaces; at most 3 + (number of planes) vertices.
struct Poly {
  Eigen::Vector3d p[10];
  int n = 0;
};

// Keeps the part with s * (x[axis] - bound) <= 0.
void clip(Poly& poly, int axis, double bound, double s) {
  Poly out;
  for (int i = 0; i < poly.n; ++i) {
    const Eigen::Vector3d& a = poly.p[i];
    const Eigen::Vector3d& b = poly.p[(i + 1) % poly.n];
    const double da = s * (a[axis] - bound), db = s * (b[axis] - bound);
    if (da <= 0.0) out.p[out.n++] = a;
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))
      out.p[out.n++] = a + (da / (da - db)) * (b - a);
  }
  poly = out;
}

// The mesh in the yaw frame: u along the jaws, v across them, z up.
struct YawFrame {
  std::vector<Eigen::Vector3d> uvz;
  std::vector<Eigen::AlignedBox3d> boxes;  // per triangle
  double c = 1.0, s = 0.0;

  YawFrame(const TriangleMesh& m, double yaw) : c(std::cos(yaw)), s(std::sin(yaw)) {
    uvz.reserve(m.vertices.size());
    for (const auto& p : m.vertices)
      uvz.emplace_back(c * p.x() + s * p.y(), -s * p.x() + c * p.y(), p.z());
    boxes.reserve(m.triangles.size());
    for (const auto& t : m.triangles) {
      Eigen::AlignedBox3d b(uvz[t[0]]);
      b.extend(uvz[t[1]]);
      b.extend(uvz[t[2]]);
      boxes.push_back(b);
    }
  }
};

struct Eval {
  TopGraspCheck check = TopGraspCheck::NoMaterial;
  double h = 0.0;
  double u_lo = kInf, u_hi = -kInf;  // material between the jaws
};

Eval evaluate(const TriangleMesh& m, const YawFrame& f, const JawGripper& g,
              const TopGraspParams& p, double cu, double cv) {
  Eval e;
  // The object's top under the palm's footprint (grown by the clearance).
  const double pu = g.palm_half.x() + p.palm_clearance, pv = g.palm_half.y() + p.palm_clearance;
  double top = -kInf;
  for (std::size_t k = 0; k < m.triangles.size(); ++k) {
    const auto& b = f.boxes[k];
    if (b.max().z() <= top || b.min().x() > cu + pu || b.max().x() < cu - pu ||
        b.min().y() > cv + pv || b.max().y() < cv - pv)
      continue;
    Poly poly;
    for (int i = 0; i < 3; ++i) poly.p[poly.n++] = f.uvz[m.triangles[k][i]];
    clip(poly, 0, cu + pu, 1.0);
    clip(poly, 0, cu - pu, -1.0);
    clip(poly, 1, cv + pv, 1.0);
    clip(poly, 1, cv - pv, -1.0);
    for (int i = 0; i < poly.n; ++i) top = std::max(top, poly.p[i].z());
  }
  if (top == -kInf) return e;
  e.h = std::max(top + p.palm_clearance - g.palm_offset,
                 p.support_z + p.tip_clearance + g.finger_reach);
  // What lies in the slab the fingers sweep: from the fingertips to the palm,
  // across the fingers' width (grown by the clearance).
  const double z_lo = e.h - g.finger_reach, z_hi = e.h + g.palm_offset;
  const double w = 0.5 * g.finger_width + p.side_clearance;
  for (std::size_t k = 0; k < m.triangles.size(); ++k) {
    const auto& b = f.boxes[k];
    if (b.min().z() > z_hi || b.max().z() < z_lo || b.min().y() > cv + w || b.max().y() < cv - w)
      continue;
    if (b.min().x() >= e.u_lo && b.max().x() <= e.u_hi) continue;
    Poly poly;
    for (int i = 0; i < 3; ++i) poly.p[poly.n++] = f.uvz[m.triangles[k][i]];
    clip(poly, 2, z_hi, 1.0);
    clip(poly, 2, z_lo, -1.0);
    clip(poly, 1, cv + w, 1.0);
    clip(poly, 1, cv - w, -1.0);
    for (int i = 0; i < poly.n; ++i) {
      e.u_lo = std::min(e.u_lo, poly.p[i].x());
      e.u_hi = std::max(e.u_hi, poly.p[i].x());
    }
  }
  const double half = 0.5 * g.opening - p.side_clearance;
  if (e.u_lo > e.u_hi)
    e.check = TopGraspCheck::NoMaterial;
  else if (e.u_hi - e.u_lo < p.min_material)
    e.check = TopGraspCheck::TooLittle;
  else if (e.u_lo < cu - half || e.u_hi > cu + half)
    e.check = TopGraspCheck::TooWide;
  else
    e.check = TopGraspCheck::Ok;
  return e;
}

Pose graspPose(const YawFrame& f, double cu, double cv, double h, double yaw) {
  Pose X = Pose::Identity();
  X.linear() = rotationFromRpy(Eigen::Vector3d(M_PI, 0.0, yaw));
  X.translation() = Eigen::Vector3d(f.c * cu - f.s * cv, f.s * cu + f.c * cv, h);
  return X;
}

}  // namespace

Pose topGraspAt(const TriangleMesh& mesh_O, const JawGripper& g, const TopGraspParams& p, double x,
                double y, double yaw, TopGraspCheck* check) {
  const YawFrame f(mesh_O, yaw);
  const double cu = f.c * x + f.s * y, cv = -f.s * x + f.c * y;
  const Eval e = evaluate(mesh_O, f, g, p, cu, cv);
  if (check) *check = e.check;
  return graspPose(f, cu, cv, e.h, yaw);
}

std::vector<Pose> topDownGrasps(const TriangleMesh& mesh_O, const JawGripper& g,
                                const TopGraspParams& p) {
  Eigen::Vector3d cog = p.p_Ocog;
  if (!cog.allFinite()) cog = mesh_O.centroid();
  struct Found {
    Pose X;
    double cu, cv, score;
  };
  std::vector<std::vector<Found>> per_yaw;
  const int n_yaw = std::max(1, static_cast<int>(std::lround(2.0 * M_PI / p.yaw_step)));
  for (int k = 0; k < n_yaw; ++k) {
    const double yaw = 2.0 * M_PI * k / n_yaw;
    const YawFrame f(mesh_O, yaw);
    Eigen::AlignedBox3d bounds;
    for (const auto& q : f.uvz) bounds.extend(q);
    const double cog_u = f.c * cog.x() + f.s * cog.y(), cog_v = -f.s * cog.x() + f.c * cog.y();
    std::vector<Found> found;
    // The grid passes through the centre of gravity.
    const auto first = [&](double lo, double c) {
      return c - std::floor((c - lo) / p.grid_step) * p.grid_step;
    };
    for (double cv = first(bounds.min().y(), cog_v); cv <= bounds.max().y() + 1e-9;
         cv += p.grid_step) {
      for (double cu = first(bounds.min().x(), cog_u); cu <= bounds.max().x() + 1e-9;
           cu += p.grid_step) {
        Eval e = evaluate(mesh_O, f, g, p, cu, cv);
        if (e.check == TopGraspCheck::NoMaterial || e.check == TopGraspCheck::TooLittle) continue;
        // Centre the jaws on the material between them, then check again.
        const double mid = 0.5 * (e.u_lo + e.u_hi);
        e = evaluate(mesh_O, f, g, p, mid, cv);
        if (e.check != TopGraspCheck::Ok) continue;
        const double du = mid - cog_u, dv = cv - cog_v;
        found.push_back({graspPose(f, mid, cv, e.h, yaw), mid, cv, std::hypot(du, dv)});
      }
    }
    std::sort(found.begin(), found.end(),
              [](const Found& a, const Found& b) { return a.score < b.score; });
    std::vector<Found> kept;
    for (const Found& c : found) {
      bool near = false;
      for (const Found& o : kept)
        near = near || std::hypot(c.cu - o.cu, c.cv - o.cv) < p.min_separation;
      if (!near) kept.push_back(c);
    }
    per_yaw.push_back(std::move(kept));
  }
  // Round-robin: the best of every yaw, then the second best, ...
  std::vector<Pose> out;
  for (std::size_t rank = 0; static_cast<int>(out.size()) < p.max_grasps; ++rank) {
    bool any = false;
    for (const auto& v : per_yaw) {
      if (rank >= v.size() || static_cast<int>(out.size()) >= p.max_grasps) continue;
      out.push_back(v[rank].X);
      any = true;
    }
    if (!any) break;
  }
  return out;
}

}  // namespace rsc::shapes
