#include "hyq/runtime/config.hpp"

#include <fstream>
#include <sstream>

namespace hyq::runtime {

namespace {
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}
// yaml-cpp's Node::operator= assigns through the handle, so walk with
// recursion on const handles instead of reassigning one.
// A part may index a list: "keyframes[2]".
YAML::Node lookup(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t i) {
  if (i == parts.size()) return node;
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const std::string& part = parts[i];
  const auto open = part.find('[');
  if (open != std::string::npos && part.back() == ']') {
    const YAML::Node list = node[part.substr(0, open)];
    std::size_t index = 0;
    try {
      index = std::stoul(part.substr(open + 1, part.size() - open - 2));
    } catch (const std::exception&) {
      return YAML::Node(YAML::NodeType::Undefined);
    }
    if (!list.IsSequence() || index >= list.size()) return YAML::Node(YAML::NodeType::Undefined);
    return lookup(list[index], parts, i + 1);
  }
  const YAML::Node next = node[part];
  if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  return lookup(next, parts, i + 1);
}

void assign(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
            const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  if (!node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  assign(node[parts[i]], parts, i + 1, value);
}
}  // namespace

Config Config::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return from_string(text.str(), path);
}

Config Config::from_string(const std::string& text, const std::string& origin) {
  Config c;
  c.origin_ = origin;
  try {
    c.root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": invalid YAML at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!c.root_ || c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  if (!c.root_.IsMap()) throw ConfigError(origin + ": the top level must be a mapping");
  return c;
}

void Config::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": invalid YAML value: " + e.msg);
  }
  assign(root_, split_key(key), 0, value);
}

YAML::Node Config::find(const std::string& key) const {
  return lookup(root_, split_key(key), 0);
}

bool Config::has(const std::string& key) const { return static_cast<bool>(find(key)); }

std::string Config::prefixed(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void Config::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(origin_ + ": key '" + prefixed(key) + "' " + problem);
}

std::vector<double> Config::get_vector(const std::string& key, std::size_t size) const {
  YAML::Node node = find(key);
  if (!node) fail(key, "missing");
  if (!node.IsSequence() || node.size() != size)
    fail(key, "must be a list of " + std::to_string(size) + " numbers");
  std::vector<double> out;
  out.reserve(size);
  for (const auto& item : node) {
    try {
      out.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "must be a list of " + std::to_string(size) + " numbers");
    }
  }
  return out;
}

std::vector<double> Config::get_vector(const std::string& key, std::size_t size,
                                       const std::vector<double>& fallback) const {
  if (!has(key)) return fallback;
  return get_vector(key, size);
}

Config Config::child(const std::string& key) const {
  YAML::Node node = find(key);
  Config c;
  c.origin_ = origin_;
  c.prefix_ = prefixed(key);
  if (!node) {
    c.root_ = YAML::Node(YAML::NodeType::Map);
  } else if (!node.IsMap()) {
    fail(key, "must be a mapping");
  } else {
    c.root_ = node;
  }
  return c;
}

}  // namespace hyq::runtime
