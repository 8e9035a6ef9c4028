#pragma once
// The immutable rigid-body model of HyQ, built from a URDF (urdfdom).
//
// Tree: body 0 is the floating base (the URDF root link with every link fixed
// to it merged in, e.g. base_link + trunk); bodies 1..12 are the children of the
// 12 revolute joints, ordered as the joint vector (lf_haa, lf_hfe, lf_kfe,
// rf_*, lh_*, rh_*), so body i is moved by joint i-1 and parent(i) < i.
// Links attached by fixed joints (trunk, the massless <leg>_foot) are merged
// into their parent body (inertia added) and kept as frames. Every body's frame
// is its URDF link frame (= the joint frame of the joint that moves it).
#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

#include "hyq/model/spatial.hpp"
#include "hyq/model/types.hpp"

namespace hyq::model {

/// Error while building a model: what() is "<source>: <problem>" on one line.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Standard gravity (world z up).
inline Eigen::Vector3d default_gravity() { return {0.0, 0.0, -9.81}; }

class Model {
 public:
  struct Body {
    std::string name;                     ///< URDF link name
    int parent = -1;                      ///< parent body, -1 for the floating base
    int joint = -1;                       ///< joint index 0..11 moving this body, -1 for the base
    SE3 joint_placement;                  ///< joint frame (= this body's frame at q = 0) in the parent body frame
    Eigen::Vector3d axis{0.0, 0.0, 1.0};  ///< unit joint axis in this body's frame
    bool axis_is_z = true;                ///< fast path for axis (0, 0, 1)
    Inertia inertia;                      ///< merged spatial inertia in this body's frame
  };
  struct Joint {
    std::string name;
    int body = -1;
    double lower = 0.0, upper = 0.0;  ///< position limits [rad] (+-inf for continuous)
    double effort = 0.0, velocity = 0.0;
    double damping = 0.0, friction = 0.0;  ///< from <dynamics>; NOT included in the algorithms
  };
  struct Frame {
    std::string name;  ///< URDF link name
    int body = -1;     ///< body it is fixed to
    SE3 placement;     ///< pose in that body's frame
  };
  /// Geometry of one leg as read from the URDF, with the constants of its
  /// analytic inverse kinematics (see leg_ik.hpp).
  struct LegGeometry {
    int haa_body = -1, hfe_body = -1, kfe_body = -1, foot_frame = -1;
    SE3 haa, hfe, kfe;                          ///< joint placements (haa in the base frame)
    Eigen::Vector3d foot;                       ///< foot point (foot frame origin) in the lower-leg frame
    double foot_radius = 0.0;                   ///< of the foot link's collision sphere (0: the URDF gives none)
    bool ik_supported = false;                  ///< geometry fits the analytic IK (z axes, HAA _|_ HFE || KFE)
    Eigen::Vector2d e2{0.0, 0.0};               ///< HFE axis in the HAA (hip) frame, xy (z component is 0)
    double d = 0.0;                             ///< constant offset of the foot along the HFE axis
    double L1 = 0.0, L2 = 0.0;                  ///< planar lengths HFE->KFE and KFE->foot
    double phi1 = 0.0, phi2 = 0.0, beta = 0.0;  ///< planar angle offsets
    double reach_max = 0.0, reach_min = 0.0;    ///< planar reach |L1 +- L2|
  };

  /// Build from a URDF file / XML string. Throws ModelError naming the source
  /// and the problem (unreadable file, malformed XML, missing joints, ...).
  static Model from_urdf_file(const std::string& path, const Eigen::Vector3d& gravity = default_gravity());
  static Model from_urdf_string(const std::string& xml, const std::string& source_name = "<urdf string>",
                                const Eigen::Vector3d& gravity = default_gravity());
  /// A copy with another gravity vector (world frame), e.g. zero for tests.
  Model with_gravity(const Eigen::Vector3d& gravity) const;

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  const Body& body(int i) const { return bodies_[static_cast<size_t>(i)]; }
  const std::vector<Body>& bodies() const { return bodies_; }
  const Joint& joint(int j) const { return joints_[static_cast<size_t>(j)]; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Frame>& frames() const { return frames_; }
  const Frame& frame(int f) const { return frames_[static_cast<size_t>(f)]; }
  /// Frame index of a URDF link name, -1 if none.
  int frame_id(const std::string& link_name) const;
  /// Body index of a URDF link name (the body it is part of), -1 if none.
  int body_id(const std::string& link_name) const;
  /// Joint index 0..11 of a URDF joint name, -1 if none.
  int joint_id(const std::string& joint_name) const;

  const LegGeometry& leg(Leg l) const { return legs_[static_cast<size_t>(l)]; }
  int foot_frame(Leg l) const { return leg(l).foot_frame; }
  int foot_body(Leg l) const { return leg(l).kfe_body; }
  /// The foot's collision sphere radius (the foot point is its centre).
  double foot_radius(Leg l) const { return leg(l).foot_radius; }

  double total_mass() const { return mass_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }
  const JointVector& lower_limits() const { return lower_; }
  const JointVector& upper_limits() const { return upper_; }
  const JointVector& effort_limits() const { return effort_; }
  const JointVector& velocity_limits() const { return velocity_; }
  const JointVector& damping() const { return damping_; }

 private:
  friend struct ModelBuilder;
  Model() = default;
  std::string name_, source_;
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  std::vector<Frame> frames_;
  std::array<LegGeometry, kNumLegs> legs_;
  double mass_ = 0.0;
  Eigen::Vector3d gravity_ = default_gravity();
  JointVector lower_, upper_, effort_, velocity_, damping_;
};

}  // namespace hyq::model
