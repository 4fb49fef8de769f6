#include "mrmp/core/robot_collision.h"

#include <fcl/math/bv/OBB.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>

#include "mrmp/core/fcl_geometry.h"

namespace mrmp {

namespace {

// Whether the enclosing capsules of two placed shapes are apart: their axes
// are farther apart than the radii add up to, with room for rounding (FCL's
// own closest points between segments).
bool capsules_apart(const MountedRobot::Capsule& ca, const Transform& ta,
                    const MountedRobot::Capsule& cb, const Transform& tb) {
  const Vec3 da = ca.half * ta.linear().col(ca.axis);
  const Vec3 db = cb.half * tb.linear().col(cb.axis);
  const Vec3 pa = ta.translation() - da, qa = ta.translation() + da;
  const Vec3 pb = tb.translation() - db, qb = tb.translation() + db;
  double s = 0, t = 0;
  fcl::Vector3d ca_pt, cb_pt;
  const double d2 =
      fcl::detail::closestPtSegmentSegment<double>(pa, qa, pb, qb, &s, &t, &ca_pt, &cb_pt);
  const double r = (ca.radius + cb.radius) * (1.0 + 1e-9) + 1e-9;
  return d2 > r * r;
}

// Whether FCL's separating-axis test of oriented boxes (its OBB bounding
// volumes') finds two boxes with half extents ha and hb apart. Its
// projections are widened by 1e-6, so "apart" is proof; "not apart" means
// overlapping or within about 1e-6 m.
bool boxes_apart(const Vec3& ha, const Transform& ta, const Vec3& hb, const Transform& tb) {
  fcl::Transform3d rel = fcl::Transform3d::Identity();
  rel.linear() = ta.linear().transpose() * tb.linear();
  rel.translation() = ta.linear().transpose() * (tb.translation() - ta.translation());
  return fcl::obbDisjoint<double>(rel, ha, hb);
}

// `exact`: FCL's narrow phase decides every pair the rejections leave. Else
// box pairs that FCL's separating-axis test does not find apart count as
// touching (see robots_may_touch).
bool placed_collide(const MountedRobot& a, const std::vector<Transform>& ta, const MountedRobot& b,
                    const std::vector<Transform>& tb, bool exact = true) {
  const size_t na = a.geometries().size(), nb = b.geometries().size();
  const auto& sa = a.model().shapes();
  const auto& sb = b.model().shapes();
  fcl::CollisionRequestd request;
  for (size_t i = 0; i < na; ++i) {
    const double ra = a.radii()[i];
    for (size_t j = 0; j < nb; ++j) {
      // Cheap rejections before the narrow phase: bounding spheres, then
      // capsules, then the separating axes of enclosing boxes (an arm's links
      // are long and thin boxes, which bounding spheres enclose loosely, and
      // FCL's box-box contact test is dear; and a link passing above a
      // pedestal is told apart from it by its height).
      const double rb = b.radii()[j];
      if ((ta[i].translation() - tb[j].translation()).squaredNorm() > (ra + rb) * (ra + rb))
        continue;
      if (capsules_apart(a.capsules()[i], ta[i], b.capsules()[j], tb[j])) continue;
      if (boxes_apart(a.box_halves()[i], ta[i], b.box_halves()[j], tb[j])) continue;
      // Two boxes are their own enclosing boxes.
      if (!exact && sa[i].shape.kind == ShapeKind::kBox && sb[j].shape.kind == ShapeKind::kBox)
        return true;
      fcl::CollisionResultd result;
      fcl::collide(a.geometries()[i].get(), to_fcl(ta[i]), b.geometries()[j].get(), to_fcl(tb[j]),
                   request, result);
      if (result.isCollision()) return true;
    }
  }
  return false;
}

}  // namespace

bool robots_collide(const MountedRobot& a, const Config& qa, const MountedRobot& b,
                    const Config& qb) {
  thread_local std::vector<Transform> ta, tb;
  a.transforms(qa, &ta);
  b.transforms(qb, &tb);
  return placed_collide(a, ta, b, tb);
}

PlacedRobot place(const MountedRobot& robot, const Config& q) {
  PlacedRobot p;
  p.robot = &robot;
  robot.transforms(q, &p.transforms);
  return p;
}

bool robots_collide(const MountedRobot& a, const Config& qa, const PlacedRobot& b) {
  thread_local std::vector<Transform> ta;
  a.transforms(qa, &ta);
  return placed_collide(a, ta, *b.robot, b.transforms);
}

bool robots_collide(const PlacedRobot& a, const PlacedRobot& b) {
  return placed_collide(*a.robot, a.transforms, *b.robot, b.transforms);
}

bool robots_may_touch(const PlacedRobot& a, const PlacedRobot& b) {
  // Pairs that reach FCL's narrow phase go through to_fcl, which rejects
  // non-finite transforms, as in robots_collide.
  return placed_collide(*a.robot, a.transforms, *b.robot, b.transforms, false);
}

bool spheres_near(const PlacedRobot& a, const PlacedRobot& b, double grow) {
  const std::vector<double>& ra = a.robot->radii();
  const std::vector<double>& rb = b.robot->radii();
  for (size_t i = 0; i < ra.size(); ++i) {
    for (size_t j = 0; j < rb.size(); ++j) {
      const double r = ra[i] + grow + rb[j];
      if ((a.transforms[i].translation() - b.transforms[j].translation()).squaredNorm() <= r * r)
        return true;
    }
  }
  return false;
}

}  // namespace mrmp
