#include "hyq/sim/sim_world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace hyq::sim {

namespace {

void init_ode_once() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

// Whether this ODE collides two cylinders (it does only when built with
// libccd, and its configuration string does not say): two crossed ones.
bool ode_collides_cylinders() {
  dGeomID a = dCreateCylinder(nullptr, 0.02, 0.3);
  dGeomID b = dCreateCylinder(nullptr, 0.02, 0.3);
  dMatrix3 R;
  dRFromAxisAndAngle(R, 1, 0, 0, 1.5707963267948966);
  dGeomSetRotation(b, R);
  dContactGeom c[4];
  const int n = dCollide(a, b, 4, c, sizeof(dContactGeom));
  dGeomDestroy(a);
  dGeomDestroy(b);
  return n > 0;
}

void to_ode(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = R(i, j);
    out[4 * i + 3] = 0;
  }
}

Eigen::Matrix3d from_ode(const dReal* R) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R[4 * i + j];
  return m;
}

Eigen::Vector3d vec(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// What a geom is, kept as its ODE user data.
struct GeomTag {
  bool robot = false;
  int body = -1;
  int foot = -1;
  bool lower_leg = false;  ///< a lower leg's or a foot's shape
  const ContactParams* contact = nullptr;
};

constexpr int kMaxContactsPerPair = 8;
constexpr std::size_t kMaxContactJoints = 512;

}  // namespace

struct SimWorld::Impl {
  void add_static_world(const WorldParams& world);

  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<dJointID> joints;
  std::vector<dGeomID> geoms;
  std::vector<GeomTag> tags;  // stable storage for geom user data
  GeomTag world_tag;
  ContactParams world_contact;
  // foot contact feedback of the current substep
  std::vector<dJointFeedback> feedback = std::vector<dJointFeedback>(kMaxContactJoints);
  std::vector<int> feedback_foot = std::vector<int>(kMaxContactJoints);
  std::size_t n_feedback = 0;
  double h = 0.001;
  std::uint32_t non_foot_bodies = 0;
  std::array<bool, 4> foot_touch{};
  bool self_collision = true;
  std::vector<int> limb;  // per body: the trunk's child it hangs from (-1: the trunk)
  std::uint32_t self_bodies = 0;

  bool may_touch(const GeomTag& t1, const GeomTag& t2) const {
    if (limb[t1.body] == limb[t2.body]) return false;
    if (limb[t1.body] < 0) return t2.lower_leg;  // the trunk: only with a lower leg or foot
    if (limb[t2.body] < 0) return t1.lower_leg;
    return true;
  }

  // spring-damper contact: ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd)
  void set_surface(dContact& c, const ContactParams& p, double mu) const {
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    c.surface.mu = mu;
    c.surface.soft_erp = h * p.kp / (h * p.kp + p.kd);
    c.surface.soft_cfm = 1.0 / (h * p.kp + p.kd);
  }

  static void near_callback(void* data, dGeomID o1, dGeomID o2) { static_cast<Impl*>(data)->collide(o1, o2); }

  void collide(dGeomID o1, dGeomID o2) {
    const auto* t1 = static_cast<const GeomTag*>(dGeomGetData(o1));
    const auto* t2 = static_cast<const GeomTag*>(dGeomGetData(o2));
    if (t1->robot && t2->robot) {
      if (self_collision && may_touch(*t1, *t2)) collide_self(o1, o2, *t1, *t2);
      return;
    }
    if (!t1->robot && !t2->robot) return;  // the world is static
    dContact c[kMaxContactsPerPair];
    const int n = dCollide(o1, o2, kMaxContactsPerPair, &c[0].geom, sizeof(dContact));
    if (n <= 0) return;
    const GeomTag* robot = t1->robot ? t1 : t2;
    const dBodyID robot_body = dGeomGetBody(t1->robot ? o1 : o2);
    const ContactParams& p = *robot->contact;
    for (int i = 0; i < n; ++i) {
      if (!t1->robot) {
        // the robot first, so that the feedback's f1 is the force on the robot
        // (ODE fills f1 only for a contact with the static world)
        std::swap(c[i].geom.g1, c[i].geom.g2);
        for (int k = 0; k < 3; ++k) c[i].geom.normal[k] = -c[i].geom.normal[k];
      }
      set_surface(c[i], p, p.mu);
      dJointID j = dJointCreateContact(world, contacts, &c[i]);
      dJointAttach(j, robot_body, nullptr);
      if (robot->foot >= 0) {
        foot_touch[robot->foot] = true;
        if (n_feedback < kMaxContactJoints) {
          dJointSetFeedback(j, &feedback[n_feedback]);
          feedback_foot[n_feedback] = robot->foot;
          ++n_feedback;
        }
      } else {
        non_foot_bodies |= 1u << robot->body;
      }
    }
  }

  void collide_self(dGeomID o1, dGeomID o2, const GeomTag& t1, const GeomTag& t2) {
    dContact c[kMaxContactsPerPair];
    const int n = dCollide(o1, o2, kMaxContactsPerPair, &c[0].geom, sizeof(dContact));
    if (n <= 0) return;
    // the softer of the two surfaces' settings (they are equal in sim.yaml)
    const ContactParams& p = t1.contact->kp <= t2.contact->kp ? *t1.contact : *t2.contact;
    for (int i = 0; i < n; ++i) {
      set_surface(c[i], p, std::min(t1.contact->mu, t2.contact->mu));
      dJointID j = dJointCreateContact(world, contacts, &c[i]);
      dJointAttach(j, dGeomGetBody(o1), dGeomGetBody(o2));
    }
    self_bodies |= (1u << t1.body) | (1u << t2.body);
  }
};

// The static world: flat ground, or the bridge between two platforms (Fig. 1).
void SimWorld::Impl::add_static_world(const WorldParams& world) {
  Impl& w = *this;
  w.world_tag.robot = false;
  auto add_static_box = [&](double cx, double cy, double cz, double lx, double ly, double lz) {
    dGeomID g = dCreateBox(w.space, lx, ly, lz);
    dGeomSetPosition(g, cx, cy, cz);
    dGeomSetData(g, &w.world_tag);
    w.geoms.push_back(g);
  };
  {
    dGeomID ground = dCreatePlane(w.space, 0, 0, 1, 0);
    dGeomSetData(ground, &w.world_tag);
    w.geoms.push_back(ground);
  }
  if (world.kind == WorldParams::Kind::bridge) {
    const WorldParams& b = world;
    const double H = b.height;
    add_static_box(b.bridge_start_x - b.platform_length / 2, 0, H / 2, b.platform_length, b.platform_width, H);
    add_static_box(b.bridge_start_x + b.bridge_length / 2, 0, H / 2, b.bridge_length, b.bridge_width, H);
    add_static_box(b.bridge_start_x + b.bridge_length + b.platform_length / 2, 0, H / 2, b.platform_length,
                   b.platform_width, H);
  }
}

SimWorld::SimWorld(RobotDescription robot, const SimParams& params)
    : robot_(std::move(robot)), params_(params), impl_(std::make_unique<Impl>()) {
  init_ode_once();
  if (robot_.feet.size() != 4) throw std::invalid_argument("the simulator needs four feet");
  if (params_.substeps < 1) throw std::invalid_argument("substeps must be at least 1");
  if (params_.self_collision && !ode_collides_cylinders())
    throw std::invalid_argument(
        "self_collision needs ODE built with libccd (leg against leg is cylinder against cylinder)");
  Impl& w = *impl_;
  w.h = params_.dt / params_.substeps;
  w.world = dWorldCreate();
  dWorldSetGravity(w.world, params_.gravity.x(), params_.gravity.y(), params_.gravity.z());
  dWorldSetCFM(w.world, 1e-10);
  dWorldSetERP(w.world, 0.2);
  dWorldSetQuickStepNumIterations(w.world, params_.quickstep_iterations);
  w.space = dHashSpaceCreate(nullptr);
  w.contacts = dJointGroupCreate(0);

  w.add_static_world(params_.world);

  // The robot, built at q = 0 so that ODE's hinge angles start at zero.
  const std::size_t nb = robot_.bodies.size();
  if (nb > 32) throw std::invalid_argument("the simulator's contact masks hold at most 32 bodies");
  std::vector<Eigen::Isometry3d> poses;
  robot_.forward_kinematics(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(num_joints()), poses);
  w.tags.resize(64);
  std::size_t n_tags = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const Body& body = robot_.bodies[i];
    dBodyID b = dBodyCreate(w.world);
    dMass m;
    const Eigen::Matrix3d& I = body.inertia;
    dMassSetParameters(&m, body.mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    dBodySetMass(b, &m);
    // ODE puts a body's origin at its centre of mass: body frame = reference
    // frame shifted by com, same axes.
    const Eigen::Vector3d p = poses[i] * body.com;
    dBodySetPosition(b, p.x(), p.y(), p.z());
    dMatrix3 R;
    to_ode(poses[i].linear(), R);
    dBodySetRotation(b, R);
    w.bodies.push_back(b);
    for (const Shape& s : body.shapes) {
      dGeomID g = nullptr;
      switch (s.kind) {
        case Shape::Kind::box:
          g = dCreateBox(w.space, s.size.x(), s.size.y(), s.size.z());
          break;
        case Shape::Kind::cylinder:
          g = dCreateCylinder(w.space, s.size.x(), s.size.y());
          break;
        case Shape::Kind::sphere:
          g = dCreateSphere(w.space, s.size.x());
          break;
      }
      dGeomSetBody(g, b);
      const Eigen::Vector3d off = s.in_body.translation() - body.com;
      dGeomSetOffsetPosition(g, off.x(), off.y(), off.z());
      dMatrix3 Rg;
      to_ode(s.in_body.linear(), Rg);
      dGeomSetOffsetRotation(g, Rg);
      if (n_tags == w.tags.size()) throw std::invalid_argument("too many collision shapes");
      GeomTag& tag = w.tags[n_tags++];
      tag.robot = true;
      tag.body = static_cast<int>(i);
      tag.foot = s.foot;
      const bool lower_leg = s.link.size() >= params_.lower_leg_suffix.size() &&
                             s.link.compare(s.link.size() - params_.lower_leg_suffix.size(),
                                            params_.lower_leg_suffix.size(), params_.lower_leg_suffix) == 0;
      tag.contact = s.foot >= 0 ? &params_.foot : lower_leg ? &params_.leg : &params_.body;
      tag.lower_leg = s.foot >= 0 || lower_leg;
      dGeomSetData(g, &tag);
      w.geoms.push_back(g);
    }
  }
  for (const Joint& j : robot_.joints) {
    dJointID h = dJointCreateHinge(w.world, nullptr);
    // body1 = child, body2 = parent: ODE's hinge angle and torque then follow
    // the URDF's sign (child rotates positively about the axis).
    dJointAttach(h, w.bodies[j.child_body], w.bodies[j.parent_body]);
    const Eigen::Isometry3d frame = poses[j.parent_body] * j.origin_in_parent;
    const Eigen::Vector3d anchor = frame.translation();
    const Eigen::Vector3d axis = frame.linear() * j.axis;
    dJointSetHingeAnchor(h, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
    dJointSetHingeParam(h, dParamLoStop, j.lower);
    dJointSetHingeParam(h, dParamHiStop, j.upper);
    w.joints.push_back(h);
  }
  w.self_collision = params_.self_collision;
  w.limb.assign(nb, -1);
  for (std::size_t i = 0; i < nb; ++i)
    for (int b = static_cast<int>(i); robot_.bodies[b].parent_joint >= 0;
         b = robot_.joints[robot_.bodies[b].parent_joint].parent_body)
      w.limb[i] = b;
  state_.q = Eigen::VectorXd::Zero(num_joints());
  state_.qd = Eigen::VectorXd::Zero(num_joints());
  for (auto& f : state_.foot_force) f.setZero();
  for (auto& f : state_.feet) f.setZero();
  qdd_ = Eigen::VectorXd::Zero(num_joints());
  qd_before_ = Eigen::VectorXd::Zero(num_joints());
  pending_.reserve(32);
  read_state();
}

SimWorld::~SimWorld() {
  Impl& w = *impl_;
  dJointGroupDestroy(w.contacts);
  dSpaceDestroy(w.space);  // destroys the geoms it holds
  dWorldDestroy(w.world);  // and the bodies and joints
}

void SimWorld::reset(const Posture& posture) {
  Impl& w = *impl_;
  if (posture.q.size() != static_cast<Eigen::Index>(num_joints()))
    throw std::invalid_argument("posture has the wrong number of joints");
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = posture.base_orientation.normalized().toRotationMatrix();
  base.translation() = posture.base_position;
  std::vector<Eigen::Isometry3d> poses;
  robot_.forward_kinematics(base, posture.q, poses);
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    const Eigen::Vector3d p = poses[i] * robot_.bodies[i].com;
    dBodySetPosition(w.bodies[i], p.x(), p.y(), p.z());
    dMatrix3 R;
    to_ode(poses[i].linear(), R);
    dBodySetRotation(w.bodies[i], R);
    dBodySetLinearVel(w.bodies[i], 0, 0, 0);
    dBodySetAngularVel(w.bodies[i], 0, 0, 0);
  }
  state_.base_linear_velocity.setZero();
  qdd_.setZero();
  read_state();
  state_.base_linear_acceleration.setZero();
  state_.base_angular_acceleration.setZero();
  // nothing touches the world yet (Eigen leaves vectors uninitialised)
  for (auto& f : state_.foot_force) f.setZero();
  state_.foot_contact = {};
  state_.non_foot_contact = false;
  state_.non_foot_contact_bodies = 0;
  state_.self_contact_bodies = 0;
}

void SimWorld::add_wrench(int body, const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  Impl& w = *impl_;
  // at the body's reference-frame origin
  const dReal* p = dBodyGetPosition(w.bodies[body]);
  const Eigen::Matrix3d R = from_ode(dBodyGetRotation(w.bodies[body]));
  const Eigen::Vector3d origin = vec(p) - R * robot_.bodies[body].com;
  pending_.push_back({body, force, torque, origin});
}

void SimWorld::step(const Eigen::VectorXd& tau) {
  Impl& w = *impl_;
  qd_before_ = state_.qd;  // preallocated: no heap allocation per step
  const Eigen::Vector3d v_before = state_.base_linear_velocity;
  const Eigen::Vector3d w_before = state_.base_angular_velocity;
  std::array<Eigen::Vector3d, 4> force_sum{};
  for (auto& f : force_sum) f.setZero();
  w.non_foot_bodies = 0;
  w.self_bodies = 0;
  w.foot_touch = {};
  for (int s = 0; s < params_.substeps; ++s) {
    for (std::size_t i = 0; i < w.joints.size(); ++i) {
      const Joint& j = robot_.joints[i];
      const double t = std::clamp(tau[static_cast<Eigen::Index>(i)], -j.effort, j.effort) -
                       j.damping * dJointGetHingeAngleRate(w.joints[i]);
      dJointAddHingeTorque(w.joints[i], t);
    }
    for (const auto& pw : pending_) {
      dBodyAddForceAtPos(w.bodies[pw.body], pw.force.x(), pw.force.y(), pw.force.z(), pw.at.x(), pw.at.y(), pw.at.z());
      dBodyAddTorque(w.bodies[pw.body], pw.torque.x(), pw.torque.y(), pw.torque.z());
    }
    w.n_feedback = 0;
    dSpaceCollide(w.space, &w, &Impl::near_callback);
    if (params_.quickstep)
      dWorldQuickStep(w.world, w.h);
    else
      dWorldStep(w.world, w.h);
    for (std::size_t k = 0; k < w.n_feedback; ++k) {
      const dJointFeedback& fb = w.feedback[k];
      force_sum[w.feedback_foot[k]] += vec(fb.f1);
    }
    dJointGroupEmpty(w.contacts);
  }
  pending_.clear();
  read_state();
  qdd_ = (state_.qd - qd_before_) / params_.dt;
  state_.base_linear_acceleration = (state_.base_linear_velocity - v_before) / params_.dt;
  state_.base_angular_acceleration = (state_.base_angular_velocity - w_before) / params_.dt;
  for (int f = 0; f < 4; ++f) {
    state_.foot_force[f] = force_sum[f] / params_.substeps;
    state_.foot_contact[f] = w.foot_touch[f];
  }
  state_.non_foot_contact_bodies = w.non_foot_bodies;
  state_.non_foot_contact = w.non_foot_bodies != 0;
  state_.self_contact_bodies = w.self_bodies;
}

void SimWorld::read_state() {
  Impl& w = *impl_;
  for (std::size_t i = 0; i < w.joints.size(); ++i) {
    state_.q[static_cast<Eigen::Index>(i)] = dJointGetHingeAngle(w.joints[i]);
    state_.qd[static_cast<Eigen::Index>(i)] = dJointGetHingeAngleRate(w.joints[i]);
  }
  const dBodyID base = w.bodies[0];
  const Eigen::Matrix3d R = from_ode(dBodyGetRotation(base));
  const Eigen::Vector3d c = robot_.bodies[0].com;
  const Eigen::Vector3d omega = vec(dBodyGetAngularVel(base));
  state_.base_orientation = Eigen::Quaterniond(R).normalized();
  state_.base_position = vec(dBodyGetPosition(base)) - R * c;
  state_.base_angular_velocity = omega;
  // velocity of the base origin = v_com + omega x (origin - com)
  state_.base_linear_velocity = vec(dBodyGetLinearVel(base)) + omega.cross(-(R * c));
  Eigen::Vector3d mc = Eigen::Vector3d::Zero(), mv = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    const double m = robot_.bodies[i].mass;
    mc += m * vec(dBodyGetPosition(w.bodies[i]));
    mv += m * vec(dBodyGetLinearVel(w.bodies[i]));
  }
  state_.com = mc / robot_.total_mass;
  state_.com_velocity = mv / robot_.total_mass;
  for (int f = 0; f < 4; ++f) {
    const Foot& foot = robot_.feet[f];
    const dBodyID b = w.bodies[foot.body];
    dVector3 p;
    const Eigen::Vector3d local = foot.centre_in_body - robot_.bodies[foot.body].com;
    dBodyGetRelPointPos(b, local.x(), local.y(), local.z(), p);
    state_.feet[f] = vec(p);
  }
}

}  // namespace hyq::sim
