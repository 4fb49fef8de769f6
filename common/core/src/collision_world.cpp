#include "mrmp/core/collision_world.h"

#include <algorithm>
#include <limits>

#include "mrmp/core/fcl_geometry.h"

namespace mrmp {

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
  // An estimate: the bulk build takes about as long as making the objects
  // did. With half as much again for safety, past the deadline means the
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

}  // namespace mrmp
