#include "mrmp/core/roadmap.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

#include "mrmp/core/space_time_search.h"

namespace mrmp {

struct NearestNeighbors::Index {
  struct Points {
    size_t dim = 0;
    std::vector<double> data;  // row-major, dim per point
    size_t kdtree_get_point_count() const { return dim == 0 ? 0 : data.size() / dim; }
    double kdtree_get_pt(size_t i, size_t d) const { return data[i * dim + d]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, Points>,
                                                 Points, -1, size_t>;
  Points points;
  std::unique_ptr<Tree> tree;
};

std::vector<NearestNeighbors::Dimension> NearestNeighbors::dimensions_of(const RobotModel& model) {
  std::vector<Dimension> dims;
  for (int i = 0; i < model.dof(); ++i)
    dims.push_back({1.0 / model.max_velocity()[i], model.is_wrapped(i)});
  return dims;
}

NearestNeighbors::NearestNeighbors(std::vector<Dimension> dimensions)
    : dims_(std::move(dimensions)), index_(std::make_unique<Index>()) {
  size_t dim = 0;
  for (const Dimension& d : dims_) dim += d.wrapped ? 2 : 1;
  index_->points.dim = dim;
  index_->tree = std::make_unique<Index::Tree>(static_cast<int>(dim), index_->points,
                                               nanoflann::KDTreeSingleIndexAdaptorParams(10));
}

NearestNeighbors::~NearestNeighbors() = default;
NearestNeighbors::NearestNeighbors(NearestNeighbors&&) noexcept = default;

std::vector<double> NearestNeighbors::embed(const Config& q) const {
  std::vector<double> e;
  e.reserve(index_->points.dim);
  for (size_t i = 0; i < dims_.size(); ++i) {
    const double x = q[static_cast<Eigen::Index>(i)];
    if (dims_[i].wrapped) {
      e.push_back(std::cos(x) * dims_[i].scale);
      e.push_back(std::sin(x) * dims_[i].scale);
    } else {
      e.push_back(x * dims_[i].scale);
    }
  }
  return e;
}

void NearestNeighbors::add(const Config& q) {
  const std::vector<double> e = embed(q);
  index_->points.data.insert(index_->points.data.end(), e.begin(), e.end());
  const size_t n = index_->points.kdtree_get_point_count();
  index_->tree->addPoints(n - 1, n - 1);
}

size_t NearestNeighbors::size() const {
  return index_->points.kdtree_get_point_count();
}

std::vector<int> NearestNeighbors::nearest(const Config& q, int k) const {
  const size_t n = std::min(size(), static_cast<size_t>(std::max(k, 0)));
  if (n == 0) return {};
  const std::vector<double> e = embed(q);
  std::vector<size_t> ids(n);
  std::vector<double> d2(n);
  nanoflann::KNNResultSet<double, size_t, size_t> result(n);
  result.init(ids.data(), d2.data());
  index_->tree->findNeighbors(result, e.data(), nanoflann::SearchParams());
  std::vector<int> out;
  for (size_t i = 0; i < result.size(); ++i) out.push_back(static_cast<int>(ids[i]));
  return out;
}

int Roadmap::add_vertex(const Config& q) {
  vertices_.push_back(q);
  adjacency_.emplace_back();
  parent_.push_back(static_cast<int>(parent_.size()));
  ++num_components_;
  nn_.add(q);
  return num_vertices() - 1;
}

int Roadmap::component(int v) const {
  int root = v;
  while (parent_[static_cast<size_t>(root)] != root) root = parent_[static_cast<size_t>(root)];
  while (parent_[static_cast<size_t>(v)] != root) {
    const int next = parent_[static_cast<size_t>(v)];
    parent_[static_cast<size_t>(v)] = root;
    v = next;
  }
  return root;
}

bool Roadmap::has_edge(int a, int b) const {
  for (const RoadmapEdge& e : edges(a)) {
    if (e.to == b) return true;
  }
  return false;
}

void Roadmap::add_edge(int a, int b, int steps, double time) {
  adjacency_[static_cast<size_t>(a)].push_back({b, steps, time});
  adjacency_[static_cast<size_t>(b)].push_back({a, steps, time});
  ++num_edges_;
  const int ra = component(a), rb = component(b);
  if (ra != rb) {
    // Smaller id as root keeps component ids independent of merge order.
    parent_[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
    --num_components_;
  }
}

namespace {

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double unit(uint64_t& state) {
  return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
}

}  // namespace

Prm::Prm(std::shared_ptr<const MotionValidator> motion, PrmOptions options)
    : motion_(std::move(motion)), options_(options), roadmap_(motion_->checker().robot().model()) {}

Prm::Prm(std::shared_ptr<const MotionValidator> motion, PrmOptions options, Roadmap roadmap,
         uint64_t samples_drawn)
    : motion_(std::move(motion)),
      options_(options),
      roadmap_(std::move(roadmap)),
      samples_drawn_(samples_drawn) {}

Config uniform_sample(uint64_t seed, uint64_t index, const Config& lo, const Config& hi) {
  uint64_t state = seed * 0xD1B54A32D192ED03ULL + index * 0x8CB92BA72F3D8DD7ULL;
  Config q(lo.size());
  for (int i = 0; i < q.size(); ++i) q[i] = lo[i] + unit(state) * (hi[i] - lo[i]);
  return q;
}

Config Prm::sample(uint64_t index) const {
  return uniform_sample(options_.seed, index, motion_->checker().lower(),
                        motion_->checker().upper());
}

int Prm::steps_for(const Config& a, const Config& b) const {
  const double t = model().motion_time(a, b) / options_.time_step;
  return std::max(1, static_cast<int>(std::ceil(t - 1e-9)));
}

void Prm::link(int v) {
  const Config& q = roadmap_.vertex(v);
  for (int u : roadmap_.nearest(q, options_.neighbors + 1)) {
    if (u == v || roadmap_.has_edge(u, v)) continue;
    const Config& p = roadmap_.vertex(u);
    const int steps = steps_for(p, q);
    if (motion_->check_motion(p, q, steps))
      roadmap_.add_edge(u, v, steps, model().motion_time(p, q));
  }
}

int Prm::grow(int samples, const StopFn& stop) {
  int added = 0;
  for (int i = 0; i < samples; ++i) {
    if (stop && stop()) break;
    const Config q = sample(samples_drawn_++);
    if (!motion_->checker().is_valid(q)) continue;
    link(roadmap_.add_vertex(q));
    ++added;
  }
  return added;
}

int Prm::grow_for(double seconds, const StopFn& stop) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  // The clock is read before every sample, so the overshoot is one sample's work.
  const StopFn until = [&] { return std::chrono::steady_clock::now() >= end || (stop && stop()); };
  return grow(std::numeric_limits<int>::max(), until);
}

std::optional<int> Prm::connect(const Config& q_in) {
  if (q_in.size() != model().dof()) return std::nullopt;
  const Config q = model().normalize(q_in);
  if (!motion_->checker().is_valid(q)) return std::nullopt;
  for (int u : roadmap_.nearest(q, 1)) {
    if (model().difference(roadmap_.vertex(u), q).cwiseAbs().maxCoeff() < 1e-12) return u;
  }
  const int v = roadmap_.add_vertex(q);
  link(v);
  return v;
}

}  // namespace mrmp

namespace mrmp {

std::shared_ptr<const StepsToGoal> Prm::steps_to(int goal) const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  const std::pair<int, long> version{roadmap_.num_vertices(), roadmap_.num_edges()};
  if (version != cache_version_) {
    cache_.clear();
    cache_version_ = version;
  }
  auto& entry = cache_[goal];
  if (!entry) {
    auto table = std::make_shared<StepsToGoal>();
    table->steps = steps_to_goal(roadmap_, goal);
    for (int s : table->steps) table->max_steps = std::max(table->max_steps, s);
    entry = std::move(table);
  }
  return entry;
}

}  // namespace mrmp
