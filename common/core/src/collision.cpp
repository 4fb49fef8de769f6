#include "mrmp/core/collision.h"

#include <fcl/math/bv/OBB.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mrmp/core/input_checks.h"

namespace mrmp {

FclGeometry make_fcl_geometry(const Shape& shape) {
  switch (shape.kind) {
    case ShapeKind::kBox:
      return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case ShapeKind::kSphere:
      return std::make_shared<fcl::Sphered>(shape.radius);
    case ShapeKind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case ShapeKind::kMesh: {
      if (!shape.mesh || shape.mesh->triangles.empty()) {
        throw std::invalid_argument("[mrmp::make_fcl_geometry] mesh '" + shape.mesh_file +
                                    "' has no triangles");
      }
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> vertices;
      vertices.reserve(shape.mesh->vertices.size());
      for (const Vec3& v : shape.mesh->vertices) vertices.push_back(v.cwiseProduct(shape.scale));
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(shape.mesh->triangles.size());
      for (const auto& t : shape.mesh->triangles) {
        triangles.emplace_back(static_cast<size_t>(t[0]), static_cast<size_t>(t[1]),
                               static_cast<size_t>(t[2]));
      }
      model->beginModel();
      model->addSubModel(vertices, triangles);
      model->endModel();
      return model;
    }
  }
  throw std::invalid_argument("[mrmp::make_fcl_geometry] unknown shape kind");
}

fcl::Transform3d to_fcl(const Transform& t) {
  if (!all_finite(t)) throw std::invalid_argument("[mrmp::to_fcl] non-finite transform");
  fcl::Transform3d f = fcl::Transform3d::Identity();
  f.linear() = t.linear();
  f.translation() = t.translation();
  return f;
}

namespace {

struct CollideData {
  bool hit = false;
};

bool collide_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* d = static_cast<CollideData*>(data);
  if (d->hit) return true;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(o1, o2, request, result);
  d->hit = result.isCollision();
  return d->hit;
}

using TreeNode = fcl::DynamicAABBTreeCollisionManagerd::DynamicAABBNode;

// Smallest distance from `object` to the obstacles under `node`, into `best`:
// the nearer subtree first, and only subtrees whose boxes are nearer than the
// best so far (FCL's own traversal starts from infinity, so it always runs one
// exact distance query; this one starts from the caller's cap).
void nearest_obstacle(const TreeNode* node, fcl::CollisionObjectd* object,
                      const fcl::DistanceRequestd& request, double* best) {
  if (node->isLeaf()) {
    fcl::DistanceResultd result;
    fcl::distance(object, static_cast<fcl::CollisionObjectd*>(node->data), request, result);
    *best = std::min(*best, result.min_distance);  // negative (-1) when they intersect
    return;
  }
  const fcl::AABBd& box = object->getAABB();
  const TreeNode* near = node->children[0];
  const TreeNode* far = node->children[1];
  double d_near = box.distance(near->bv), d_far = box.distance(far->bv);
  if (d_far < d_near) {
    std::swap(near, far);
    std::swap(d_near, d_far);
  }
  if (d_near < *best) nearest_obstacle(near, object, request, best);
  if (d_far<*best&& * best> 0) nearest_obstacle(far, object, request, best);
}

}  // namespace

CollisionWorld::CollisionWorld(const Workspace& workspace)
    : CollisionWorld(workspace, std::function<bool()>{}) {}

CollisionWorld::CollisionWorld(const Workspace& workspace, const std::function<bool()>& stop,
                               std::optional<std::chrono::steady_clock::time_point> deadline)
    : workspace_(workspace), manager_(std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>()) {
  const auto t0 = std::chrono::steady_clock::now();
  // 4096 primitives take about a millisecond to make and register.
  constexpr size_t kStride = 4096;
  objects_.reserve(workspace_.obstacles.size());
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(workspace_.obstacles.size());
  for (size_t i = 0; i < workspace_.obstacles.size(); ++i) {
    const Shape& s = workspace_.obstacles[i];
    // A mesh's BVH may take long on its own: the clock before each.
    if (stop && (i % kStride == 0 || s.kind == ShapeKind::kMesh) && stop()) {
      complete_ = false;
      return;
    }
    objects_.push_back(
        std::make_unique<fcl::CollisionObjectd>(make_fcl_geometry(s), to_fcl(s.pose.transform())));
    raw.push_back(objects_.back().get());
  }
  if (stop && stop()) {
    complete_ = false;
    return;
  }
  // The bulk build took 1.05 s for 100 000 boxes whose objects took 0.98 s
  // to make: with half as much again for safety, past the deadline means the
  // request would time out anyway, only later.
  if (deadline && raw.size() >= kStride &&
      std::chrono::steady_clock::now() + (std::chrono::steady_clock::now() - t0) * 3 / 2 >
          *deadline) {
    complete_ = false;
    return;
  }
  // One bulk registration: the manager builds its tree top-down from all
  // the boxes at once in setup().
  manager_->registerObjects(raw);
  manager_->setup();
}

bool CollisionWorld::collides(fcl::CollisionObjectd* object) const {
  if (objects_.empty()) return false;
  CollideData data;
  manager_->collide(object, &data, collide_callback);
  return data.hit;
}

double CollisionWorld::distance(fcl::CollisionObjectd* object, double enough) const {
  const TreeNode* root = manager_->getTree().getRoot();
  double best = enough;
  if (root && object->getAABB().distance(root->bv) < best) {
    const fcl::DistanceRequestd request;
    nearest_obstacle(root, object, request, &best);
  }
  return std::max(0.0, best);
}

double CollisionWorld::min_obstacle_extent() const {
  double m = std::numeric_limits<double>::infinity();
  for (const Shape& s : workspace_.obstacles) m = std::min(m, s.min_extent());
  return m;
}

const char* to_string(Validity v) {
  switch (v) {
    case Validity::kValid:
      return "valid";
    case Validity::kNonFinite:
      return "non_finite";
    case Validity::kWrongDimension:
      return "wrong_dimension";
    case Validity::kOutsideCspace:
      return "outside_cspace";
    case Validity::kOutsideBounds:
      return "outside_bounds";
    case Validity::kObstacle:
      return "obstacle";
  }
  return "?";
}

MountedRobot::MountedRobot(std::shared_ptr<const RobotModel> model, const Pose& base)
    : model_(std::move(model)), base_pose_(base), base_(base.transform()) {
  for (const AttachedShape& a : model_->shapes()) {
    const Shape& shape = a.shape;
    geometries_.push_back(make_fcl_geometry(shape));
    radii_.push_back(shape.bounding_radius());
    Capsule c;
    switch (shape.kind) {
      case ShapeKind::kBox: {
        // The longest side is the segment; the radius reaches the corners of
        // the cross-section.
        shape.size.maxCoeff(&c.axis);
        c.half = 0.5 * shape.size[c.axis];
        c.radius = 0.5 * std::hypot(shape.size[(c.axis + 1) % 3], shape.size[(c.axis + 2) % 3]);
        break;
      }
      case ShapeKind::kCylinder:  // FCL's cylinders lie along z
        c.axis = 2;
        c.half = 0.5 * shape.length;
        c.radius = shape.radius;
        break;
      case ShapeKind::kSphere:
      case ShapeKind::kMesh:
        c.radius = radii_.back();
        break;
    }
    if (c.radius >= radii_.back())
      c = Capsule{0, 0.0, radii_.back()};  // never looser than the sphere
    capsules_.push_back(c);
    switch (shape.kind) {
      case ShapeKind::kBox:
        box_halves_.push_back(0.5 * shape.size);
        break;
      case ShapeKind::kCylinder:
        box_halves_.push_back(Vec3(shape.radius, shape.radius, 0.5 * shape.length));
        break;
      case ShapeKind::kSphere:
      case ShapeKind::kMesh:
        box_halves_.push_back(Vec3::Constant(radii_.back()));
        break;
    }
  }
}

Aabb robot_aabb(const MountedRobot& robot, const Config& q, std::vector<Transform>* tf) {
  robot.transforms(q, tf);
  Aabb box{Vec3::Constant(std::numeric_limits<double>::infinity()),
           Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (size_t s = 0; s < tf->size(); ++s) {
    const Aabb b = world_aabb(robot.model().shapes()[s].shape, (*tf)[s]);
    box.min = box.min.cwiseMin(b.min);
    box.max = box.max.cwiseMax(b.max);
  }
  return box;
}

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
      // are long and thin boxes: Scenario II's low level spent a quarter of
      // its time, then a third, in FCL's box-box contact test; and a link
      // passing above a pedestal is told apart from it by its height).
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

ValidityChecker::ValidityChecker(std::shared_ptr<const CollisionWorld> world,
                                 std::shared_ptr<const MountedRobot> robot)
    : world_(std::move(world)), robot_(std::move(robot)) {
  robot_->model().cspace_bounds(world_->workspace().bounds, &lower_, &upper_);
}

std::unique_ptr<ValidityChecker::Scratch> ValidityChecker::acquire() const {
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!pool_.empty()) {
      auto s = std::move(pool_.back());
      pool_.pop_back();
      return s;
    }
  }
  auto s = std::make_unique<Scratch>();
  for (const FclGeometry& g : robot_->geometries())
    s->objects.push_back(std::make_unique<fcl::CollisionObjectd>(g));
  return s;
}

void ValidityChecker::release(std::unique_ptr<Scratch> s) const {
  std::lock_guard<std::mutex> lock(pool_mutex_);
  pool_.push_back(std::move(s));
}

Validity ValidityChecker::check_bounds(const Config& q, std::vector<Transform>* transforms) const {
  const RobotModel& model = robot_->model();
  if (q.size() != model.dof()) return Validity::kWrongDimension;
  if (!q.allFinite()) return Validity::kNonFinite;
  for (int i = 0; i < q.size(); ++i) {
    if (model.is_wrapped(i)) continue;  // any angle is a valid yaw
    if (q[i] < lower_[i] || q[i] > upper_[i]) return Validity::kOutsideCspace;
  }
  robot_->transforms(q, transforms);
  const auto& shapes = model.shapes();
  const Aabb& bounds = world_->workspace().bounds;
  for (size_t i = 0; i < shapes.size(); ++i) {
    if (!bounds.contains(world_aabb(shapes[i].shape, (*transforms)[i])))
      return Validity::kOutsideBounds;
  }
  return Validity::kValid;
}

Validity ValidityChecker::check_bounds(const Config& q) const {
  thread_local std::vector<Transform> transforms;
  return check_bounds(q, &transforms);
}

Validity ValidityChecker::check(const Config& q) const {
  auto scratch = acquire();
  Validity result = check_bounds(q, &scratch->transforms);
  if (result == Validity::kValid) {
    for (size_t i = 0; i < scratch->objects.size(); ++i) {
      fcl::CollisionObjectd* obj = scratch->objects[i].get();
      obj->setTransform(to_fcl(scratch->transforms[i]));
      obj->computeAABB();
      if (world_->collides(obj)) {
        result = Validity::kObstacle;
        break;
      }
    }
  }
  release(std::move(scratch));
  return result;
}

double ValidityChecker::clearance(const Config& q, double enough) const {
  auto scratch = acquire();
  double c = check_bounds(q, &scratch->transforms) == Validity::kValid ? enough : 0.0;
  for (size_t i = 0; i < scratch->objects.size() && c > 0; ++i) {
    fcl::CollisionObjectd* obj = scratch->objects[i].get();
    obj->setTransform(to_fcl(scratch->transforms[i]));
    obj->computeAABB();
    c = world_->distance(obj, c);
  }
  release(std::move(scratch));
  return c;
}

MotionValidator::MotionValidator(std::shared_ptr<const ValidityChecker> checker, double resolution)
    : checker_(std::move(checker)), resolution_(resolution) {
  if (!(resolution_ > 0) || !std::isfinite(resolution_)) {
    throw std::invalid_argument("[mrmp::MotionValidator] resolution must be positive");
  }
}

bool MotionValidator::check_motion(const Config& a, const Config& b, int steps) const {
  const RobotModel& model = checker_->robot().model();
  const double reach = model.max_displacement(a, b);
  // Also NaN: no float-to-int overflow, no unbounded sample list.
  if (!(reach / resolution_ < kMaxMotionChecks) || steps > kMaxMotionChecks / 10) return false;
  const long n = std::max<long>(1, static_cast<long>(std::ceil(reach / resolution_)));
  std::vector<double> fractions;
  for (long i = 1; i < n; ++i) fractions.push_back(static_cast<double>(i) / static_cast<double>(n));
  const long sub = 10L * steps;
  for (long i = 1; i < sub; ++i)
    fractions.push_back(static_cast<double>(i) / static_cast<double>(sub));
  std::sort(fractions.begin(), fractions.end());
  fractions.erase(std::unique(fractions.begin(), fractions.end()), fractions.end());
  if (fractions.empty()) return true;
  // Midpoints first: collisions are found sooner than by a sweep.
  std::vector<std::pair<size_t, size_t>> queue{{0, fractions.size()}};
  for (size_t head = 0; head < queue.size(); ++head) {
    const auto [lo, hi] = queue[head];
    if (lo >= hi) continue;
    const size_t mid = lo + (hi - lo) / 2;
    if (!checker_->is_valid(model.interpolate(a, b, fractions[mid]))) return false;
    queue.emplace_back(lo, mid);
    queue.emplace_back(mid + 1, hi);
  }
  return true;
}

double default_motion_resolution(const RobotModel& model, const CollisionWorld& world) {
  const double feature = std::min(model.min_extent(), world.min_obstacle_extent());
  const double r = 0.25 * feature;
  if (!std::isfinite(r) || r <= 0) return 0.05;
  const Aabb& b = world.workspace().bounds;
  const double diagonal = (b.max - b.min).norm();
  const double floor = std::isfinite(diagonal) ? diagonal * kMinResolutionFraction : 0.0;
  return std::min(std::max(r, floor), 0.05);
}

}  // namespace mrmp
