#include "hyq/sim/robot_description.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace hyq::sim {

namespace {

// urdfdom reports parse errors through console_bridge; keep the last one so
// the caller can give a single line naming the file and the problem.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && last_error.empty()) last_error = text;
  }
  std::string last_error;
};

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

struct Builder {
  const urdf::ModelInterface& model;
  const std::string& path;
  RobotDescription out;
  std::map<std::string, int> joint_index;  // revolute joint name -> index in the requested order
  std::map<std::string, int> foot_index;
  std::vector<Joint> joints;

  [[noreturn]] void fail(const std::string& problem) const { throw std::runtime_error(path + ": " + problem); }

  // Adds link (and the fixed subtree below it) to body b, with link frame
  // link_in_body; starts new bodies at moving joints.
  void add_link(const urdf::Link& link, int b, const Eigen::Isometry3d& link_in_body) {
    out.link_body.emplace_back(link.name, b);
    Body& body = out.bodies[b];
    if (link.inertial && link.inertial->mass > 0) {
      const auto& in = *link.inertial;
      const Eigen::Isometry3d frame = link_in_body * to_iso(in.origin);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::Matrix3d I_body = frame.linear() * I * frame.linear().transpose();
      const Eigen::Vector3d c = frame.translation();
      // merge: parallel-axis theorem about the new combined CoM
      const double m0 = body.mass, m1 = in.mass, m = m0 + m1;
      const Eigen::Vector3d com = (m0 * body.com + m1 * c) / m;
      auto shift = [](double mass, const Eigen::Vector3d& d) {
        return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      };
      body.inertia = body.inertia + shift(m0, body.com - com) + I_body + shift(m1, c - com);
      body.com = com;
      body.mass = m;
    }
    const auto feet_it = foot_index.find(link.name);
    for (const auto& col : link.collision_array) {
      if (!col || !col->geometry) continue;
      Shape s;
      s.link = link.name;
      s.in_body = link_in_body * to_iso(col->origin);
      switch (col->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& g = static_cast<const urdf::Box&>(*col->geometry);
          s.kind = Shape::Kind::box;
          s.size = Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& g = static_cast<const urdf::Cylinder&>(*col->geometry);
          s.kind = Shape::Kind::cylinder;
          s.size = Eigen::Vector3d(g.radius, g.length, 0);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& g = static_cast<const urdf::Sphere&>(*col->geometry);
          s.kind = Shape::Kind::sphere;
          s.size = Eigen::Vector3d(g.radius, 0, 0);
          break;
        }
        default:
          fail("link '" + link.name + "': only box, cylinder and sphere collision shapes are simulated");
      }
      if (feet_it != foot_index.end()) {
        if (s.kind != Shape::Kind::sphere) fail("foot link '" + link.name + "' must have a sphere collision");
        s.foot = feet_it->second;
        Foot& f = out.feet[feet_it->second];
        f.link = link.name;
        f.body = b;
        f.centre_in_body = s.in_body.translation();
        f.radius = s.size.x();
      }
      out.bodies[b].shapes.push_back(s);
    }
    for (const auto& child_joint : link.child_joints) {
      const urdf::Joint& j = *child_joint;
      const urdf::LinkConstSharedPtr child = model.getLink(j.child_link_name);
      if (!child) fail("joint '" + j.name + "' names a missing child link");
      const Eigen::Isometry3d origin = link_in_body * to_iso(j.parent_to_joint_origin_transform);
      if (j.type == urdf::Joint::FIXED) {
        add_link(*child, b, origin);
        continue;
      }
      if (j.type != urdf::Joint::REVOLUTE) fail("joint '" + j.name + "': only revolute and fixed joints are simulated");
      const auto it = joint_index.find(j.name);
      if (it == joint_index.end()) fail("revolute joint '" + j.name + "' is not in the simulator's joint list");
      if (!j.limits) fail("joint '" + j.name + "' has no <limit>");
      Joint& J = joints[it->second];
      J.name = j.name;
      J.parent_body = b;
      J.origin_in_parent = origin;
      J.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
      J.lower = j.limits->lower;
      J.upper = j.limits->upper;
      J.effort = j.limits->effort;
      J.velocity = j.limits->velocity;
      J.damping = j.dynamics ? j.dynamics->damping : 0.0;
      if (!(J.lower < J.upper)) fail("joint '" + j.name + "': lower limit is not below the upper limit");
      if (!(J.effort > 0)) fail("joint '" + j.name + "': effort limit must be positive");
      Body nb;
      nb.name = child->name;
      nb.parent_joint = it->second;
      out.bodies.push_back(nb);
      J.child_body = static_cast<int>(out.bodies.size()) - 1;
      add_link(*child, J.child_body, Eigen::Isometry3d::Identity());
    }
  }
};

}  // namespace

RobotDescription RobotDescription::from_urdf_file(const std::string& path, const std::vector<std::string>& joint_order,
                                                  const std::vector<std::string>& foot_links) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw std::runtime_error(path + ": not a valid URDF" +
                             (capture.last_error.empty() ? std::string() : ": " + capture.last_error));
  if (!model->getRoot()) throw std::runtime_error(path + ": the URDF has no root link");

  Builder b{*model, path, {}, {}, {}, {}};
  for (std::size_t i = 0; i < joint_order.size(); ++i) b.joint_index[joint_order[i]] = static_cast<int>(i);
  for (std::size_t i = 0; i < foot_links.size(); ++i) b.foot_index[foot_links[i]] = static_cast<int>(i);
  b.joints.resize(joint_order.size());
  b.out.feet.resize(foot_links.size());
  Body root;
  root.name = model->getRoot()->name;
  b.out.bodies.push_back(root);
  b.add_link(*model->getRoot(), 0, Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < b.joints.size(); ++i)
    if (b.joints[i].child_body < 0) b.fail("joint '" + joint_order[i] + "' is missing");
  for (std::size_t i = 0; i < b.out.feet.size(); ++i)
    if (b.out.feet[i].body < 0) b.fail("foot link '" + foot_links[i] + "' is missing or has no sphere collision");
  for (const Body& body : b.out.bodies) {
    if (!(body.mass > 0)) b.fail("body '" + body.name + "' has no mass");
    b.out.total_mass += body.mass;
  }
  b.out.joints = std::move(b.joints);
  return b.out;
}

void RobotDescription::forward_kinematics(const Eigen::Isometry3d& base, const Eigen::VectorXd& q,
                                          std::vector<Eigen::Isometry3d>& poses) const {
  poses.resize(bodies.size());
  poses[0] = base;
  // bodies are stored parents first (depth-first construction)
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Joint& j = joints[bodies[i].parent_joint];
    poses[i] = poses[j.parent_body] * j.origin_in_parent *
               Eigen::Isometry3d(Eigen::AngleAxisd(q[bodies[i].parent_joint], j.axis));
  }
}

}  // namespace hyq::sim
