#include "mrmp/core/timed_obstacles.h"

#include <algorithm>
#include <utility>

namespace mrmp {

namespace {

bool boxes_overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

}  // namespace

std::shared_ptr<const TimedObstacles::Track> TimedObstacles::track(
    std::shared_ptr<const MountedRobot> robot, std::vector<Config> samples) {
  auto t = std::make_shared<Track>();
  t->robot = std::move(robot);
  t->samples = std::move(samples);
  t->placed.resize(t->samples.size());
  t->boxes.reserve(t->samples.size());
  for (size_t k = 0; k < t->samples.size(); ++k) {
    t->placed[k].robot = t->robot.get();
    t->boxes.push_back(robot_aabb(*t->robot, t->samples[k], &t->placed[k].transforms));
  }
  return t;
}

void TimedObstacles::add(std::shared_ptr<const MountedRobot> robot, std::vector<Config> samples) {
  add(track(std::move(robot), std::move(samples)));
}

void TimedObstacles::add(std::shared_ptr<const Track> track) {
  tracks_.push_back(std::move(track));
}

bool TimedObstacles::collides(const MountedRobot& robot, const Config& q, long k) const {
  thread_local PlacedRobot me;
  me.robot = &robot;
  const Aabb box = robot_aabb(robot, q, &me.transforms);
  return collides(me, box, k);
}

bool TimedObstacles::collides(const PlacedRobot& me, const Aabb& box, long k) const {
  for (const auto& t : tracks_) {
    const size_t idx = std::min(static_cast<size_t>(k), t->samples.size() - 1);
    if (boxes_overlap(box, t->boxes[idx]) && robots_collide(me, t->placed[idx])) return true;
  }
  return false;
}

long TimedObstacles::last_collision(const MountedRobot& robot, const Config& q) const {
  PlacedRobot me;
  me.robot = &robot;
  const Aabb box = robot_aabb(robot, q, &me.transforms);
  long last = -1;
  for (const auto& t : tracks_) {
    for (long k = static_cast<long>(t->samples.size()) - 1; k > last; --k) {
      const auto idx = static_cast<size_t>(k);
      if (boxes_overlap(box, t->boxes[idx]) && robots_collide(me, t->placed[idx])) {
        last = k;
        break;
      }
    }
  }
  return last;
}

int TimedObstacles::rest_step(const MountedRobot& robot, const Config& q) const {
  const long last = last_collision(robot, q);
  return last < 0 ? 0 : static_cast<int>(last / substeps_) + 1;
}

long TimedObstacles::horizon() const {
  long h = 0;
  for (const auto& t : tracks_) h = std::max(h, static_cast<long>(t->samples.size()) - 1);
  return h;
}

}  // namespace mrmp
