#include "hyq/runtime/posture.hpp"

#include "hyq/runtime/process.hpp"

namespace hyq::runtime {

namespace {

// The mapping at `key`; each field missing from it is `base`'s (none: required).
Posture posture_of(const Config& c, const std::string& key, const Posture* base = nullptr) {
  Posture p;
  const auto v3 = [](const Eigen::Vector3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
  const auto pos =
      base ? c.get_vector(key + ".base_position", 3, v3(base->base_position)) : c.get_vector(key + ".base_position", 3);
  const Eigen::Quaterniond o = base ? base->base_orientation : Eigen::Quaterniond::Identity();
  const auto ori = c.get_vector(key + ".base_orientation", 4, {o.w(), o.x(), o.y(), o.z()});
  const std::vector<double> q_base =
      base ? std::vector<double>(base->q.data(), base->q.data() + 12) : std::vector<double>{};
  const auto q = base ? c.get_vector(key + ".q", 12, q_base) : c.get_vector(key + ".q", 12);
  p.base_position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  p.base_orientation = Eigen::Quaterniond(ori[0], ori[1], ori[2], ori[3]);
  if (p.base_orientation.norm() < 1e-6) c.fail(key + ".base_orientation", "is not a rotation");
  p.base_orientation.normalize();
  p.q = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(q.data());
  return p;
}

Config load_postures() { return Config::load(postures_file()); }

Posture named_posture(const Config& cfg, const std::string& key, const std::string& name) {
  const Config postures = load_postures();
  if (!postures.has(name)) {
    std::string known;
    for (const auto& n : posture_names()) known += (known.empty() ? "" : ", ") + n;
    cfg.fail(key, "names no posture '" + name + "' (" + postures_file() + " has: " + known + ")");
  }
  const Posture p = posture_of(postures, name);
  for (const std::string& unused : postures.unused_keys())
    if (unused.rfind(name + ".", 0) == 0)
      postures.fail(unused, "is not a posture's key (base_position, base_orientation, q)");
  return p;
}

}  // namespace

std::string postures_file() { return Process::config_path("robot/postures.yaml"); }

std::vector<std::string> posture_names() {
  std::vector<std::string> names;
  const Config postures = load_postures();
  for (const auto& entry : postures.root()) names.push_back(entry.first.as<std::string>());
  return names;
}

Posture read_posture(const Config& cfg, const std::string& key) {
  const YAML::Node node = cfg.node(key);
  if (node && node.IsScalar()) return named_posture(cfg, key, cfg.get<std::string>(key));
  if (cfg.has(key + ".name")) {
    const Posture base = named_posture(cfg, key + ".name", cfg.get<std::string>(key + ".name"));
    return posture_of(cfg, key, &base);
  }
  return posture_of(cfg, key);
}

Eigen::Matrix<double, 12, 1> read_joint_posture(const Config& cfg, const std::string& key) {
  const YAML::Node node = cfg.node(key);
  if (node && node.IsScalar()) return named_posture(cfg, key, cfg.get<std::string>(key)).q;
  const auto q = cfg.get_vector(key, 12);
  return Eigen::Map<const Eigen::Matrix<double, 12, 1>>(q.data());
}

}  // namespace hyq::runtime
