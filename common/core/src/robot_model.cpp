#include "mrmp/core/robot_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mrmp {

Config make_config(std::initializer_list<double> values) {
  Config q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) q[i++] = x;
  return q;
}

const char* to_string(RobotKind kind) {
  switch (kind) {
    case RobotKind::kHolonomic2d:
      return "holonomic_2d";
    case RobotKind::kPlanar:
      return "planar";
    case RobotKind::kFreeFlyer:
      return "free_flyer";
    case RobotKind::kSerialChain:
      return "serial_chain";
  }
  return "?";
}

int mobile_dof(RobotKind kind) {
  switch (kind) {
    case RobotKind::kHolonomic2d:
      return 2;
    case RobotKind::kPlanar:
      return 3;
    case RobotKind::kFreeFlyer:
      return 4;
    case RobotKind::kSerialChain:
      return -1;
  }
  return -1;
}

RobotModel::RobotModel(std::string name, RobotKind kind, std::vector<Shape> geometry,
                       std::vector<Joint> joints, Eigen::VectorXd max_velocity)
    : name_(std::move(name)),
      kind_(kind),
      joints_(std::move(joints)),
      max_velocity_(std::move(max_velocity)) {
  const int n = is_mobile() ? mobile_dof(kind_) : static_cast<int>(joints_.size());
  if (max_velocity_.size() != n) {
    throw std::invalid_argument("[mrmp::RobotModel] model '" + name_ + "': expected " +
                                std::to_string(n) + " velocity bounds, got " +
                                std::to_string(max_velocity_.size()));
  }
  if (!(max_velocity_.array() > 0).all() || !max_velocity_.allFinite()) {
    throw std::invalid_argument("[mrmp::RobotModel] model '" + name_ +
                                "': velocity bounds must be positive and finite");
  }
  wrapped_.assign(static_cast<size_t>(n), false);
  if (kind_ == RobotKind::kPlanar) wrapped_[2] = true;
  if (kind_ == RobotKind::kFreeFlyer) wrapped_[3] = true;

  for (Shape& s : geometry) shapes_.push_back({-1, std::move(s)});
  for (size_t j = 0; j < joints_.size(); ++j) {
    for (const Shape& s : joints_[j].link) shapes_.push_back({static_cast<int>(j), s});
  }

  for (const AttachedShape& a : shapes_) {
    mobile_reach_ = std::max(mobile_reach_, a.shape.pose.xyz.norm() + a.shape.bounding_radius());
  }
  // A point carried by joint k moves, under a rotation of joint j <= k, by at most
  // |angle| times its distance from joint j's origin; bound that distance by the
  // chain of origin offsets in between.
  joint_reach_.assign(joints_.size(), 0.0);
  for (size_t j = 0; j < joints_.size(); ++j) {
    double offset = 0.0;
    for (size_t k = j; k < joints_.size(); ++k) {
      if (k > j) offset += joints_[k].origin.xyz.norm();
      for (const Shape& s : joints_[k].link) {
        joint_reach_[j] =
            std::max(joint_reach_[j], offset + s.pose.xyz.norm() + s.bounding_radius());
      }
    }
  }
  for (const Joint& j : joints_) {
    const Transform tf = j.origin.transform();
    origin_rt_.push_back({tf.linear(), tf.translation()});
    unit_axis_.push_back(j.axis.normalized());
  }
  for (const AttachedShape& a : shapes_) {
    shape_tf_.push_back(a.shape.pose.transform());
    shape_rt_.push_back({shape_tf_.back().linear(), shape_tf_.back().translation()});
  }
}

void RobotModel::cspace_bounds(const Aabb& ws, Config* lower, Config* upper) const {
  const int n = dof();
  lower->resize(n);
  upper->resize(n);
  switch (kind_) {
    case RobotKind::kHolonomic2d:
      *lower << ws.min.x(), ws.min.y();
      *upper << ws.max.x(), ws.max.y();
      break;
    case RobotKind::kPlanar:
      *lower << ws.min.x(), ws.min.y(), -M_PI;
      *upper << ws.max.x(), ws.max.y(), M_PI;
      break;
    case RobotKind::kFreeFlyer:
      *lower << ws.min.x(), ws.min.y(), ws.min.z(), -M_PI;
      *upper << ws.max.x(), ws.max.y(), ws.max.z(), M_PI;
      break;
    case RobotKind::kSerialChain:
      for (int j = 0; j < n; ++j) {
        (*lower)[j] = joints_[static_cast<size_t>(j)].lower;
        (*upper)[j] = joints_[static_cast<size_t>(j)].upper;
      }
      break;
  }
}

Config RobotModel::difference(const Config& a, const Config& b) const {
  Config d = b - a;
  for (int i = 0; i < d.size(); ++i) {
    if (is_wrapped(i)) d[i] = wrap_angle(d[i]);
  }
  return d;
}

Config RobotModel::interpolate(const Config& a, const Config& b, double s) const {
  Config q = a + s * difference(a, b);
  for (int i = 0; i < q.size(); ++i) {
    if (is_wrapped(i)) q[i] = wrap_angle(q[i]);
  }
  return q;
}

double RobotModel::motion_time(const Config& a, const Config& b) const {
  return (difference(a, b).cwiseAbs().array() / max_velocity_.array()).maxCoeff();
}

double RobotModel::max_displacement(const Config& a, const Config& b) const {
  const Config d = difference(a, b).cwiseAbs();
  switch (kind_) {
    case RobotKind::kHolonomic2d:
      return d.head<2>().norm();
    case RobotKind::kPlanar:
      return d.head<2>().norm() + mobile_reach_ * d[2];
    case RobotKind::kFreeFlyer:
      return d.head<3>().norm() + mobile_reach_ * d[3];
    case RobotKind::kSerialChain: {
      double m = 0.0;
      for (int j = 0; j < d.size(); ++j) m += joint_reach_[static_cast<size_t>(j)] * d[j];
      return m;
    }
  }
  return 0.0;
}

Config RobotModel::normalize(const Config& q) const {
  Config r = q;
  for (int i = 0; i < r.size(); ++i) {
    if (is_wrapped(i)) r[i] = wrap_angle(r[i]);
  }
  return r;
}

namespace {

// a b and a v, written out: Eigen leaves its 3x3 product loops as calls at
// -O2. Each entry sums its three products in Eigen's order (k = 0, 1, 2).
Eigen::Matrix3d mul(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  Eigen::Matrix3d m;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) m(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  }
  return m;
}

Vec3 mul(const Eigen::Matrix3d& a, const Vec3& v) {
  return Vec3(a(0, 0) * v[0] + a(0, 1) * v[1] + a(0, 2) * v[2],
              a(1, 0) * v[0] + a(1, 1) * v[1] + a(1, 2) * v[2],
              a(2, 0) * v[0] + a(2, 1) * v[1] + a(2, 2) * v[2]);
}

}  // namespace

void RobotModel::shape_transforms(const Config& q, const Transform& base,
                                  std::vector<Transform>* out) const {
  out->resize(shapes_.size());
  if (is_mobile()) {
    Transform frame = base;
    switch (kind_) {
      case RobotKind::kHolonomic2d:
        frame.translate(Vec3(q[0], q[1], 0.0));
        break;
      case RobotKind::kPlanar: {
        frame.translate(Vec3(q[0], q[1], 0.0));
        // The yaw matrix written out rather than as an AngleAxis, whose (2, 2)
        // entry (1 - cos) + cos is 1 - 2^-53 for some yaws: so, on a base with
        // a vertical z axis, every shape's height is the same, to the bit, at
        // every configuration, and edge checks need not re-check the floor and
        // ceiling (check_edge in roadmap.cpp).
        const double c = std::cos(q[2]), s = std::sin(q[2]);
        Eigen::Matrix3d yaw;
        yaw << c, -s, 0, s, c, 0, 0, 0, 1;
        frame.linear() *= yaw;
        break;
      }
      case RobotKind::kFreeFlyer:
        frame.translate(Vec3(q[0], q[1], q[2]));
        frame.rotate(Eigen::AngleAxisd(q[3], Vec3::UnitZ()));
        break;
      case RobotKind::kSerialChain:
        break;
    }
    for (size_t i = 0; i < shapes_.size(); ++i) (*out)[i] = frame * shape_tf_[i];
    return;
  }
  // Serial chain: frames[j] is joint j's frame after its rotation. The
  // products are written with fixed-size 3x3 matrices: Eigen's Isometry3d
  // product works on blocks of the 4x4 matrices, which GCC compiles to calls
  // (and forward kinematics runs at every check of an arm's roadmap). The
  // same sums in the same order, so the same transforms.
  thread_local std::vector<Rigid> frames;
  frames.resize(joints_.size());
  const Rigid root{base.linear(), base.translation()};
  Rigid t = root;
  for (size_t j = 0; j < joints_.size(); ++j) {
    const Rigid& o = origin_rt_[j];
    t.p = mul(t.r, o.p) + t.p;
    const Eigen::Matrix3d r1 = mul(t.r, o.r);
    const Eigen::Matrix3d rj =
        Eigen::AngleAxisd(q[static_cast<Eigen::Index>(j)], unit_axis_[j]).toRotationMatrix();
    t.r = mul(r1, rj);
    frames[j] = t;
  }
  for (size_t i = 0; i < shapes_.size(); ++i) {
    const int f = shapes_[i].frame;
    const Rigid& frame = f < 0 ? root : frames[static_cast<size_t>(f)];
    const Rigid& s = shape_rt_[i];
    Transform& tf = (*out)[i];
    tf.matrix().row(3) << 0.0, 0.0, 0.0, 1.0;
    tf.linear() = mul(frame.r, s.r);
    tf.translation() = mul(frame.r, s.p) + frame.p;
  }
}

double RobotModel::min_extent() const {
  double m = std::numeric_limits<double>::infinity();
  for (const AttachedShape& a : shapes_) m = std::min(m, a.shape.min_extent());
  return m;
}

}  // namespace mrmp
