// Model construction from a URDF (urdfdom): tree walk, fixed-joint merging,
// canonical joint order, leg geometry and IK constants.
#include "hyq/model/model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>

#include "hyq/model/data.hpp"

namespace hyq::model {

const char* leg_name(Leg leg) {
  switch (leg) {
    case Leg::LF:
      return "lf";
    case Leg::RF:
      return "rf";
    case Leg::LH:
      return "lh";
    case Leg::RH:
      return "rh";
  }
  return "?";
}

const char* leg_joint_name(LegJoint joint) {
  switch (joint) {
    case LegJoint::HAA:
      return "haa";
    case LegJoint::HFE:
      return "hfe";
    case LegJoint::KFE:
      return "kfe";
  }
  return "?";
}

std::string short_joint_name(int j) {
  return std::string(leg_name(static_cast<Leg>(j / kJointsPerLeg))) + "_" +
         leg_joint_name(static_cast<LegJoint>(j % kJointsPerLeg));
}

std::vector<std::string> urdf_joint_names() {
  std::vector<std::string> names;
  for (int j = 0; j < kNumJoints; ++j) names.push_back(short_joint_name(j) + "_joint");
  return names;
}

std::vector<std::string> foot_link_names() {
  std::vector<std::string> names;
  for (Leg leg : kAllLegs) names.push_back(std::string(leg_name(leg)) + "_foot");
  return names;
}

namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
  throw ModelError(one_line(source + ": " + problem));
}

/// Captures urdfdom's console_bridge messages instead of printing them.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

SE3 to_se3(const urdf::Pose& pose) {
  const Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {quat.normalized().toRotationMatrix(), Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z)};
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

struct ModelBuilder {
  /// The URDF's kinematic tree, bodies in depth-first order (body 0 the root),
  /// fixed joints merged into their parent body.
  struct Tree {
    std::vector<Model::Body> bodies;
    std::vector<Model::Frame> frames;
    std::vector<urdf::JointConstSharedPtr> body_joint;  ///< URDF joint of each body (null for the root)
  };
  static Model build(const urdf::ModelInterface& urdf_model, const std::string& source, const Eigen::Vector3d& gravity);
  static Tree walk_tree(const urdf::ModelInterface& u, const std::string& source);
  static std::vector<int> canonical_order(const Tree& tree, const std::string& source);
  static Model::Joint joint_from_urdf(const urdf::Joint& uj, int body, const std::string& source);
  static void compute_leg_geometry(Model& m, const std::string& source);
  static void read_foot_radii(Model& m, const urdf::ModelInterface& u);
};

ModelBuilder::Tree ModelBuilder::walk_tree(const urdf::ModelInterface& u, const std::string& source) {
  urdf::LinkConstSharedPtr root = u.getRoot();
  if (!root) fail(source, "URDF has no root link");
  Tree tree;
  std::vector<Model::Body>& bodies = tree.bodies;
  bodies.push_back({});
  bodies[0].name = root->name;
  tree.body_joint.push_back(nullptr);

  std::function<void(const urdf::Link&, int, const SE3&)> visit = [&](const urdf::Link& link, int body,
                                                                      const SE3& placement) {
    tree.frames.push_back({link.name, body, placement});
    if (link.inertial) {
      const urdf::Inertial& in = *link.inertial;
      if (!std::isfinite(in.mass) || in.mass < 0.0)
        fail(source, "link '" + link.name + "' has an invalid mass " + std::to_string(in.mass));
      Eigen::Matrix3d Ic;
      Ic << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!Ic.allFinite()) fail(source, "link '" + link.name + "' has a non-finite inertia");
      const SE3 X = to_se3(in.origin);
      if (!finite(X.p)) fail(source, "link '" + link.name + "' has a non-finite inertial origin");
      const Inertia I_link = Inertia::FromMassComInertia(in.mass, X.p, X.R * Ic * X.R.transpose());
      bodies[static_cast<size_t>(body)].inertia += I_link.transformed_by(placement);
    }
    for (const urdf::JointSharedPtr& j : link.child_joints) {
      if (!j) continue;
      urdf::LinkConstSharedPtr child = u.getLink(j->child_link_name);
      if (!child) fail(source, "joint '" + j->name + "' has no child link '" + j->child_link_name + "'");
      const SE3 Xj = to_se3(j->parent_to_joint_origin_transform);
      if (!finite(Xj.p) || !Xj.R.allFinite()) fail(source, "joint '" + j->name + "' has a non-finite origin");
      switch (j->type) {
        case urdf::Joint::FIXED:
          visit(*child, body, placement * Xj);
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: {
          Model::Body b;
          b.name = child->name;
          b.parent = body;
          b.joint_placement = placement * Xj;
          Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
          if (!finite(axis) || axis.norm() < 1e-9) fail(source, "joint '" + j->name + "' has an invalid axis");
          axis.normalize();
          b.axis = axis;
          b.axis_is_z = (axis - Eigen::Vector3d::UnitZ()).norm() < 1e-12;
          bodies.push_back(b);
          tree.body_joint.push_back(j);
          visit(*child, static_cast<int>(bodies.size()) - 1, SE3::Identity());
          break;
        }
        default:
          fail(source, "joint '" + j->name + "' has an unsupported type (only revolute, continuous and fixed)");
      }
    }
  };
  visit(*root, 0, SE3::Identity());
  return tree;
}

/// The new index of each body of the tree: body 1 + j for joint j in
/// lf_haa, lf_hfe, ... rh_kfe (urdf_joint_names()).
std::vector<int> ModelBuilder::canonical_order(const Tree& tree, const std::string& source) {
  const int nb_found = static_cast<int>(tree.bodies.size());
  if (nb_found - 1 != kNumJoints) {
    std::ostringstream os;
    os << "found " << nb_found - 1 << " movable joints, expected the " << kNumJoints
       << " HyQ leg joints <leg>_<haa|hfe|kfe>_joint";
    fail(source, os.str());
  }
  std::vector<int> new_index(static_cast<size_t>(nb_found), -1);
  new_index[0] = 0;
  const std::vector<std::string> names = urdf_joint_names();
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string& name = names[static_cast<size_t>(j)];
    int found = -1;
    for (int b = 1; b < nb_found; ++b)
      if (tree.body_joint[static_cast<size_t>(b)]->name == name) found = b;
    if (found < 0) fail(source, "missing revolute joint '" + name + "'");
    new_index[static_cast<size_t>(found)] = 1 + j;
  }
  return new_index;
}

Model::Joint ModelBuilder::joint_from_urdf(const urdf::Joint& uj, int body, const std::string& source) {
  Model::Joint jt;
  jt.name = uj.name;
  jt.body = body;
  if (uj.type == urdf::Joint::CONTINUOUS || !uj.limits) {
    jt.lower = -std::numeric_limits<double>::infinity();
    jt.upper = std::numeric_limits<double>::infinity();
  } else {
    jt.lower = uj.limits->lower;
    jt.upper = uj.limits->upper;
  }
  if (uj.limits) {
    jt.effort = uj.limits->effort;
    jt.velocity = uj.limits->velocity;
  }
  if (uj.type == urdf::Joint::REVOLUTE && !(jt.lower <= jt.upper))
    fail(source, "joint '" + uj.name + "' has lower limit > upper limit");
  if (uj.dynamics) {
    jt.damping = uj.dynamics->damping;
    jt.friction = uj.dynamics->friction;
  }
  return jt;
}

Model ModelBuilder::build(const urdf::ModelInterface& u, const std::string& source, const Eigen::Vector3d& gravity) {
  Model m;
  m.name_ = u.getName();
  m.source_ = source;
  m.gravity_ = gravity;
  const Tree tree = walk_tree(u, source);
  const std::vector<int> new_index = canonical_order(tree, source);
  const int nb_found = static_cast<int>(tree.bodies.size());
  m.bodies_.resize(static_cast<size_t>(nb_found));
  m.joints_.resize(kNumJoints);
  for (int b = 0; b < nb_found; ++b) {
    const int nbi = new_index[static_cast<size_t>(b)];
    Model::Body body = tree.bodies[static_cast<size_t>(b)];
    if (b > 0) {
      body.parent = new_index[static_cast<size_t>(body.parent)];
      body.joint = nbi - 1;
      m.joints_[static_cast<size_t>(body.joint)] =
          joint_from_urdf(*tree.body_joint[static_cast<size_t>(b)], nbi, source);
    }
    m.bodies_[static_cast<size_t>(nbi)] = body;
  }
  for (int i = 1; i < nb_found; ++i)
    if (m.bodies_[static_cast<size_t>(i)].parent >= i)
      fail(source, "joint '" + m.joints_[static_cast<size_t>(i - 1)].name + "' is not below its leg's previous joint");
  m.frames_ = tree.frames;
  for (Model::Frame& f : m.frames_) f.body = new_index[static_cast<size_t>(f.body)];

  m.mass_ = 0.0;
  for (const Model::Body& b : m.bodies_) m.mass_ += b.inertia.m;
  if (!(m.mass_ > 0.0)) fail(source, "the robot has no mass");
  for (int j = 0; j < kNumJoints; ++j) {
    const Model::Joint& jt = m.joints_[static_cast<size_t>(j)];
    m.lower_[j] = jt.lower;
    m.upper_[j] = jt.upper;
    m.effort_[j] = jt.effort;
    m.velocity_[j] = jt.velocity;
    m.damping_[j] = jt.damping;
  }
  compute_leg_geometry(m, source);
  read_foot_radii(m, u);
  return m;
}

void ModelBuilder::read_foot_radii(Model& m, const urdf::ModelInterface& u) {
  for (Leg leg : kAllLegs) {
    const urdf::LinkConstSharedPtr link = u.getLink(std::string(leg_name(leg)) + "_foot");
    if (!link) continue;
    for (const urdf::CollisionSharedPtr& c : link->collision_array)
      if (c && c->geometry && c->geometry->type == urdf::Geometry::SPHERE)
        m.legs_[static_cast<size_t>(leg_index(leg))].foot_radius =
            static_cast<const urdf::Sphere&>(*c->geometry).radius;
  }
}

void ModelBuilder::compute_leg_geometry(Model& m, const std::string& source) {
  for (Leg leg : kAllLegs) {
    Model::LegGeometry& g = m.legs_[static_cast<size_t>(leg_index(leg))];
    g.haa_body = 1 + joint_index(leg, LegJoint::HAA);
    g.hfe_body = 1 + joint_index(leg, LegJoint::HFE);
    g.kfe_body = 1 + joint_index(leg, LegJoint::KFE);
    const std::string lname = leg_name(leg);
    if (m.body(g.haa_body).parent != 0 || m.body(g.hfe_body).parent != g.haa_body ||
        m.body(g.kfe_body).parent != g.hfe_body)
      fail(source, "leg " + lname + ": expected the chain base -> haa -> hfe -> kfe");
    g.foot_frame = m.frame_id(lname + "_foot");
    if (g.foot_frame < 0) fail(source, "missing foot link '" + lname + "_foot'");
    if (m.frame(g.foot_frame).body != g.kfe_body)
      fail(source, "foot link '" + lname + "_foot' is not fixed to the lower leg moved by " + lname + "_kfe_joint");
    g.haa = m.body(g.haa_body).joint_placement;
    g.hfe = m.body(g.hfe_body).joint_placement;
    g.kfe = m.body(g.kfe_body).joint_placement;
    g.foot = m.frame(g.foot_frame).placement.p;

    // Analytic IK constants (see leg_ik.hpp).
    const Eigen::Vector3d e2 = g.hfe.R.col(2);
    const bool z_axes = m.body(g.haa_body).axis_is_z && m.body(g.hfe_body).axis_is_z && m.body(g.kfe_body).axis_is_z;
    const bool perpendicular = std::abs(e2.z()) < 1e-9;
    const bool parallel = (g.kfe.R.col(2) - Eigen::Vector3d::UnitZ()).norm() < 1e-9;
    g.e2 = Eigen::Vector2d(e2.x(), e2.y()).normalized();
    const double w_z = g.kfe.p.z() + g.foot.z();
    g.d = g.hfe.p.dot(e2) + w_z;
    g.L1 = std::hypot(g.kfe.p.x(), g.kfe.p.y());
    g.L2 = std::hypot(g.foot.x(), g.foot.y());
    g.phi1 = std::atan2(g.kfe.p.y(), g.kfe.p.x());
    g.phi2 = std::atan2(g.foot.y(), g.foot.x());
    g.beta = std::atan2(g.kfe.R(1, 0), g.kfe.R(0, 0));
    g.reach_max = g.L1 + g.L2;
    g.reach_min = std::abs(g.L1 - g.L2);
    g.ik_supported = z_axes && perpendicular && parallel && g.L1 > 1e-9 && g.L2 > 1e-9;
  }
}

Model Model::from_urdf_string(const std::string& xml, const std::string& source_name, const Eigen::Vector3d& gravity) {
  static std::mutex mutex;  // console_bridge's output handler is process-global
  std::lock_guard<std::mutex> lock(mutex);
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr parsed;
  std::string exception_text;
  try {
    parsed = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!parsed) {
    std::string why = !exception_text.empty() ? exception_text : capture.first_error;
    if (why.empty()) why = "not a valid URDF";
    fail(source_name, "malformed URDF: " + why);
  }
  return ModelBuilder::build(*parsed, source_name, gravity);
}

Model Model::from_urdf_file(const std::string& path, const Eigen::Vector3d& gravity) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the URDF file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path, "cannot read the URDF file");
  return from_urdf_string(ss.str(), path, gravity);
}

Model Model::with_gravity(const Eigen::Vector3d& gravity) const {
  Model m = *this;
  m.gravity_ = gravity;
  return m;
}

int Model::frame_id(const std::string& link_name) const {
  for (size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int Model::body_id(const std::string& link_name) const {
  const int f = frame_id(link_name);
  return f < 0 ? -1 : frames_[static_cast<size_t>(f)].body;
}

int Model::joint_id(const std::string& joint_name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

Data::Data(const Model& model) {
  const size_t nb = static_cast<size_t>(model.num_bodies());
  liMi.assign(nb, SE3::Identity());
  oMi.assign(nb, SE3::Identity());
  oMf.assign(model.frames().size(), SE3::Identity());
  v.assign(nb, Motion::Zero());
  a_bias.assign(nb, Motion::Zero());
  a.assign(nb, Motion::Zero());
  f.assign(nb, Force::Zero());
  Ycrb.assign(nb, Inertia::Zero());
  subtree_mass.assign(nb, 0.0);
  subtree_mc.assign(nb, Eigen::Vector3d::Zero());
  for (int k = 0; k < kNumLegs; ++k) {
    foot_pos_world[k].setZero();
    foot_pos_base[k].setZero();
    foot_vel_world[k].setZero();
    foot_vel_base[k].setZero();
    foot_Jdot_v_world[k].setZero();
    foot_Jdot_v_base[k].setZero();
    J_foot_world[k].setZero();
    J_foot_base[k].setZero();
  }
  mass = model.total_mass();
  J_com.setZero();
  M.setZero();
  tau.setZero();
  nle.setZero();
  g.setZero();
  ddq.setZero();
}

}  // namespace hyq::model
