#include "mrmp/core/roadmap.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numeric>
#include <tuple>
#include <utility>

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

namespace {

// The embedding of q (see NearestNeighbors), appended to `out`.
void embed_into(const std::vector<NearestNeighbors::Dimension>& dims, const Config& q,
                std::vector<double>* out) {
  for (size_t i = 0; i < dims.size(); ++i) {
    const double x = q[static_cast<Eigen::Index>(i)];
    if (dims[i].wrapped) {
      out->push_back(std::cos(x) * dims[i].scale);
      out->push_back(std::sin(x) * dims[i].scale);
    } else {
      out->push_back(x * dims[i].scale);
    }
  }
}

}  // namespace

std::vector<double> NearestNeighbors::embed(const Config& q) const {
  std::vector<double> e;
  e.reserve(index_->points.dim);
  embed_into(dims_, q, &e);
  return e;
}

void NearestNeighbors::add(const Config& q) {
  embed_into(dims_, q, &index_->points.data);
  const size_t n = index_->points.kdtree_get_point_count();
  index_->tree->addPoints(n - 1, n - 1);
}

size_t NearestNeighbors::size() const {
  return index_->points.kdtree_get_point_count();
}

std::vector<int> NearestNeighbors::nearest(const Config& q, int k) const {
  const size_t n = std::min(size(), static_cast<size_t>(std::max(k, 0)));
  if (n == 0) return {};
  // Per-thread buffers: queries allocate only their answer.
  thread_local std::vector<double> e, d2;
  thread_local std::vector<size_t> ids;
  e.clear();
  embed_into(dims_, q, &e);
  ids.resize(n);
  d2.resize(n);
  nanoflann::KNNResultSet<double, size_t, size_t> result(n);
  result.init(ids.data(), d2.data());
  index_->tree->findNeighbors(result, e.data(), nanoflann::SearchParams());
  std::vector<int> out(result.size());
  for (size_t i = 0; i < result.size(); ++i) out[i] = static_cast<int>(ids[i]);
  return out;
}

int Roadmap::add_vertex(const Config& q) {
  vertices_.push_back(q);
  adjacency_.emplace_back();
  parent_.push_back(static_cast<int>(parent_.size()));
  ++num_components_;
  ++revision_;
  nn_.add(q);
  return num_vertices() - 1;
}

void Roadmap::join(int a, int b) const {
  const int ra = component(a), rb = component(b);
  if (ra != rb) {
    // Smaller id as root keeps component ids independent of merge order.
    parent_[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
    --num_components_;
  }
}

void Roadmap::rebuild_components() const {
  components_stale_ = false;
  std::iota(parent_.begin(), parent_.end(), 0);
  num_components_ = num_vertices();
  for (int a = 0; a < num_vertices(); ++a) {
    for (const RoadmapEdge& e : edges(a)) join(a, e.to);
  }
}

int Roadmap::num_components() const {
  if (components_stale_) rebuild_components();
  return num_components_;
}

int Roadmap::component(int v) const {
  if (components_stale_) rebuild_components();
  int root = v;
  while (parent_[static_cast<size_t>(root)] != root) root = parent_[static_cast<size_t>(root)];
  while (parent_[static_cast<size_t>(v)] != root) {
    const int next = parent_[static_cast<size_t>(v)];
    parent_[static_cast<size_t>(v)] = root;
    v = next;
  }
  return root;
}

const RoadmapEdge* Roadmap::edge(int a, int b) const {
  for (const RoadmapEdge& e : edges(a)) {
    if (e.to == b) return &e;
  }
  return nullptr;
}

void Roadmap::add_edge(int a, int b, int steps, double time, bool checked) {
  adjacency_[static_cast<size_t>(a)].push_back({b, steps, time, checked});
  adjacency_[static_cast<size_t>(b)].push_back({a, steps, time, checked});
  ++num_edges_;
  if (!checked) ++num_unchecked_;
  ++revision_;
  join(a, b);
}

void Roadmap::mark_checked(int a, int b) {
  RoadmapEdge* ab = find_edge(a, b);
  RoadmapEdge* ba = find_edge(b, a);
  if (!ab || !ba || ab->checked) return;
  ab->checked = ba->checked = true;
  --num_unchecked_;
}

RemovedEdge Roadmap::remove_edge(int a, int b) {
  RemovedEdge removed;
  const RoadmapEdge* ab = edge(a, b);
  if (!ab) return removed;
  if (!ab->checked) --num_unchecked_;
  auto erase = [this](int from, int to, RoadmapEdge* out) {
    auto& adj = adjacency_[static_cast<size_t>(from)];
    auto it =
        std::find_if(adj.begin(), adj.end(), [to](const RoadmapEdge& e) { return e.to == to; });
    *out = *it;
    const size_t at = static_cast<size_t>(it - adj.begin());
    adj.erase(it);
    return at;
  };
  removed.a = a;
  removed.b = b;
  removed.at_a = erase(a, b, &removed.ab);
  removed.at_b = erase(b, a, &removed.ba);
  --num_edges_;
  ++revision_;
  components_stale_ = true;
  return removed;
}

void Roadmap::restore_edge(const RemovedEdge& r) {
  if (r.a < 0) return;
  auto& adj_a = adjacency_[static_cast<size_t>(r.a)];
  auto& adj_b = adjacency_[static_cast<size_t>(r.b)];
  adj_a.insert(adj_a.begin() + static_cast<std::ptrdiff_t>(r.at_a), r.ab);
  adj_b.insert(adj_b.begin() + static_cast<std::ptrdiff_t>(r.at_b), r.ba);
  ++num_edges_;
  if (!r.ab.checked) ++num_unchecked_;
  ++revision_;
  if (!components_stale_) join(r.a, r.b);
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

// MotionValidator::check_motion(a, b, steps), answered without its per-call
// and per-configuration allocations: the same configurations (bit for bit:
// a + f * (b - a) with the shortest turn, for the union of the resolution
// fractions i / n and the tenths of the steps, merged instead of sorted), in
// buffers kept per thread. If check_motion changes, this must too; `mrmp bench
// prm` compares the roadmaps with OMPL's, which calls check_motion.
//
// Without `certify`, every configuration is checked by the same
// ValidityChecker in check_motion's bisection order (midpoints first:
// collisions are found sooner than by a sweep). With sampled configurations
// ~1 cm apart (tenths of a time step), these checks are most of a PRM's build.
//
// With `certify`, the same bisection asks for the clearance c at a range's
// midpoint f instead: the smaller of the distance to the obstacles
// (ValidityChecker::clearance) and every moving shape's gap to the bound faces
// it can move towards. No point of the robot moves farther than
// |g - f| * max_displacement(a, b) between the configurations at f and g, so
// every sampled g with |g - f| * max_displacement <= c - kMargin is clear of
// the obstacles and inside the bounds. Where only the gap is too small (along
// a wall), the obstacle clearance's range is certified and its configurations
// get the exact (cheap) bounds check, ValidityChecker::check_bounds. (With
// the gap left out of c, every such range would be bounds-checked: on an arm,
// whose pedestal rests on the floor, that is every configuration of every
// edge.) The C-space bounds are no distance, but
// a + f * d is monotone in f in floating point, so the two ends of a certified
// range are checked against them. The ranges on either side are certified in
// turn. Where the clearance certifies fewer than kMinCertified configurations
// (the edge grazes an obstacle there), the midpoint is checked as check_motion
// checks it, and so are the halves unless they are long. The verdict is the
// same either way: a certificate only skips checks that would pass.
// Stays long: the certified-range queue and its scratch share state that a split would thread.
bool check_edge(const MotionValidator& motion, const Config& a, const Config& b, int steps,
                bool certify) {
  // FCL's distances are exact up to its GJK tolerance (1e-6); a millimetre
  // keeps every certificate clear of it and of rounding.
  constexpr double kMargin = 1e-3;
  // An estimate: a distance query costs about as much as three or four
  // validity checks, so certifying fewer than three configurations does not
  // pay; 16 after a tight spot is a guess, untuned.
  constexpr size_t kMinCertified = 3;
  constexpr size_t kMinAfterTight = 16;
  struct Range {
    size_t lo, hi;
    bool certify;
  };
  struct Scratch {
    std::vector<double> fractions;
    std::vector<Range> queue;
    Config d, q, end;
    std::vector<Transform> transforms;
  };
  thread_local Scratch s;
  const ValidityChecker& checker = motion.checker();
  const RobotModel& model = checker.robot().model();
  const double reach = model.max_displacement(a, b);
  // As check_motion: too many configurations to check (or NaN) is invalid.
  if (!(reach / motion.resolution() < kMaxMotionChecks) || steps > kMaxMotionChecks / 10)
    return false;
  const long n = std::max<long>(1, static_cast<long>(std::ceil(reach / motion.resolution())));
  const long sub = 10L * steps;
  std::vector<double>& fr = s.fractions;
  fr.clear();
  for (long i = 1, j = 1; i < n || j < sub;) {
    const double fi = i < n ? static_cast<double>(i) / static_cast<double>(n)
                            : std::numeric_limits<double>::infinity();
    const double fj = j < sub ? static_cast<double>(j) / static_cast<double>(sub)
                              : std::numeric_limits<double>::infinity();
    if (fi <= fj) {
      fr.push_back(fi);
      ++i;
      if (fi == fj) ++j;  // one check for a fraction in both sequences
    } else {
      fr.push_back(fj);
      ++j;
    }
  }
  if (fr.empty()) return true;
  s.d = model.difference(a, b);
  const auto at = [&](size_t k, Config* q) {
    *q = a + fr[k] * s.d;
    for (Eigen::Index i = 0; i < q->size(); ++i) {
      if (model.is_wrapped(static_cast<int>(i))) (*q)[i] = wrap_angle((*q)[i]);
    }
  };
  // Planar and holonomic robots on a base with a vertical z axis keep every
  // shape's height, to the bit (see RobotModel::shape_transforms): a shape
  // resting on the floor touches it everywhere along the edge, and validly.
  const Transform& base = checker.robot().base();
  const bool level =
      (model.kind() == RobotKind::kHolonomic2d || model.kind() == RobotKind::kPlanar) &&
      base.linear()(2, 0) == 0.0 && base.linear()(2, 1) == 0.0;
  const Aabb& bounds = checker.world().workspace().bounds;
  const bool chain = model.kind() == RobotKind::kSerialChain;
  // The smallest gap at q from a shape to a bound face it can move towards.
  // A serial chain's base geometry never moves, and it is inside the bounds
  // wherever the certified configuration s.q is (ValidityChecker::clearance
  // checks them), so it is left out: a pedestal resting on the floor would
  // otherwise have no gap and no edge of an arm could be certified.
  const auto bounds_gap = [&](const Config& q) {
    checker.robot().transforms(q, &s.transforms);
    double gap = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < s.transforms.size(); ++i) {
      if (chain && model.shapes()[i].frame < 0) continue;
      const Aabb box = world_aabb(model.shapes()[i].shape, s.transforms[i]);
      for (int axis = 0; axis < (level ? 2 : 3); ++axis) {
        gap = std::min({gap, box.min[axis] - bounds.min[axis], bounds.max[axis] - box.max[axis]});
      }
    }
    return gap;
  };
  const auto in_cspace = [&](const Config& q) {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (model.is_wrapped(static_cast<int>(i))) continue;
      if (q[i] < checker.lower()[i] || q[i] > checker.upper()[i]) return false;
    }
    return true;
  };
  certify = certify && std::isfinite(reach);
  s.queue.clear();
  s.queue.push_back({0, fr.size(), certify && fr.size() >= kMinCertified});
  for (size_t head = 0; head < s.queue.size(); ++head) {
    const Range r = s.queue[head];
    if (r.lo >= r.hi) continue;
    const size_t mid = r.lo + (r.hi - r.lo) / 2;
    at(mid, &s.q);
    bool tight = false;
    if (r.certify) {
      const double f = fr[mid];
      // The clearance that would certify the whole range: no need to measure more.
      const double enough = reach * std::max(f - fr[r.lo], fr[r.hi - 1] - f) + 2 * kMargin;
      // The sampled configurations within clearance c of f, [lo, hi).
      const auto within = [&](double c) -> std::pair<size_t, size_t> {
        if (c <= 0) return {mid, mid};
        const double df = reach > 0 ? c / reach : std::numeric_limits<double>::infinity();
        const auto first = fr.begin();
        return {static_cast<size_t>(std::lower_bound(first + static_cast<long>(r.lo),
                                                     first + static_cast<long>(mid), f - df) -
                                    first),
                static_cast<size_t>(std::upper_bound(first + static_cast<long>(mid),
                                                     first + static_cast<long>(r.hi), f + df) -
                                    first)};
      };
      // Every point of the robot stays within reach * |g - f| of where it is
      // at f: a range within the obstacle clearance is clear of the
      // obstacles, and one within the gap to the bounds too is inside them.
      // Where the gap is the smaller and certifies too little (along a
      // wall), the obstacle clearance's range gets the exact (cheap) bounds
      // check at each configuration instead.
      const double clear = checker.clearance(s.q, enough) - kMargin;
      const double gap = bounds_gap(s.q) - kMargin;
      auto [lo, hi] = within(std::min(clear, gap));
      bool bounds_checked = false;
      if (hi - lo < kMinCertified && gap < clear) {
        std::tie(lo, hi) = within(clear);
        bounds_checked = true;
      }
      if (hi - lo >= kMinCertified) {
        // The C-space bounds are no distance: a + f * d is monotone in f,
        // so the range's two ends are checked against them.
        at(lo, &s.end);
        if (!in_cspace(s.end)) return false;
        at(hi - 1, &s.end);
        if (!in_cspace(s.end)) return false;
        if (bounds_checked) {
          for (size_t k = lo; k < hi; ++k) {
            if (k == mid) continue;
            at(k, &s.end);
            if (checker.check_bounds(s.end) != Validity::kValid) return false;
          }
        }
        s.queue.push_back({r.lo, lo, lo - r.lo >= kMinCertified});
        s.queue.push_back({hi, r.hi, r.hi - hi >= kMinCertified});
        continue;
      }
      tight = true;
    }
    if (!checker.is_valid(s.q)) return false;
    // Next to a tight spot, only ranges long enough to reach farther from it
    // are worth another distance query.
    const size_t min_range = tight ? kMinAfterTight : kMinCertified;
    s.queue.push_back({r.lo, mid, r.certify && mid - r.lo >= min_range});
    s.queue.push_back({mid + 1, r.hi, r.certify && r.hi - mid - 1 >= min_range});
  }
  return true;
}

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
  if (!(t < kMaxEdgeSteps)) return kMaxEdgeSteps;  // also NaN: no float-to-int overflow
  return std::max(1, static_cast<int>(std::ceil(t - 1e-9)));
}

void Prm::link(int v) {
  const Config& q = roadmap_.vertex(v);
  for (int u : roadmap_.nearest(q, options_.neighbors + 1)) {
    if (u == v || roadmap_.has_edge(u, v)) continue;
    const Config& p = roadmap_.vertex(u);
    const int steps = steps_for(p, q);
    if (steps >= kMaxEdgeSteps) continue;  // too long to be an edge (see kMaxEdgeSteps)
    if (lazy_edges_) {
      roadmap_.add_edge(u, v, steps, model().motion_time(p, q), false);
    } else if (check_edge(*motion_, p, q, steps, options_.clearance_certificates)) {
      roadmap_.add_edge(u, v, steps, model().motion_time(p, q));
    }
  }
}

bool Prm::check_walk(const std::vector<int>& walk, std::vector<RemovedEdge>* removed) {
  if (roadmap_.num_unchecked_edges() == 0) return true;
  bool valid = true;
  for (size_t i = 1; i < walk.size(); ++i) {
    const int a = walk[i - 1], b = walk[i];
    if (a == b) continue;
    const RoadmapEdge* e = roadmap_.edge(a, b);
    if (!e) {
      valid = false;  // removed by an earlier step of this walk
      continue;
    }
    if (e->checked) continue;
    if (check_edge(*motion_, roadmap_.vertex(a), roadmap_.vertex(b), e->steps,
                   options_.clearance_certificates)) {
      roadmap_.mark_checked(a, b);
    } else {
      const RemovedEdge r = roadmap_.remove_edge(a, b);
      if (removed) removed->push_back(r);
      valid = false;
    }
  }
  return valid;
}

void Prm::restore_edges(const std::vector<RemovedEdge>& removed) {
  for (auto it = removed.rbegin(); it != removed.rend(); ++it) roadmap_.restore_edge(*it);
}

bool Prm::connected(int a, int b) {
  while (roadmap_.same_component(a, b)) {
    if (roadmap_.num_unchecked_edges() == 0) return true;
    const std::shared_ptr<const StepsToGoal> to_b = steps_to(b);
    const std::vector<int>& h = to_b->steps;
    std::vector<int> walk{a};
    while (walk.back() != b) {
      const int v = walk.back();
      for (const RoadmapEdge& e : roadmap_.edges(v)) {
        if (h[static_cast<size_t>(e.to)] >= 0 &&
            h[static_cast<size_t>(e.to)] + e.steps == h[static_cast<size_t>(v)]) {
          walk.push_back(e.to);
          break;
        }
      }
    }
    if (check_walk(walk)) return true;
  }
  return false;
}

long Prm::check_all_edges(const StopFn& stop) {
  long removed = 0;
  for (int a = 0; a < roadmap_.num_vertices() && roadmap_.num_unchecked_edges() > 0; ++a) {
    std::vector<int> unchecked;
    for (const RoadmapEdge& e : roadmap_.edges(a)) {
      if (!e.checked && e.to > a) unchecked.push_back(e.to);
    }
    for (int b : unchecked) {
      if (stop && stop()) return removed;
      if (!check_walk({a, b})) ++removed;
    }
  }
  return removed;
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
  const uint64_t version = roadmap_.revision();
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
