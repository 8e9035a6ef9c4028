#include "hyq/runtime/config.hpp"

#include <filesystem>
#include <fstream>
#include <map>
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

void assign(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  if (!node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  assign(node[parts[i]], parts, i + 1, value);
}

// The key that pairs an entry of a list with one of the base's: its `name`,
// else its `executable` ("" if it has neither).
std::string entry_key(const YAML::Node& entry) {
  if (!entry.IsMap()) return "";
  for (const char* k : {"name", "executable"})
    if (entry[k] && entry[k].IsScalar()) return entry[k].as<std::string>();
  return "";
}
bool keyed(const YAML::Node& list) {
  for (const auto& entry : list)
    if (entry_key(entry).empty()) return false;
  return true;
}
}  // namespace

YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over) {
  if (base.IsMap() && over.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& kv : base) out[kv.first.as<std::string>()] = YAML::Clone(kv.second);
    for (const auto& kv : over) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node in_base = base[key];
      out[key] = in_base ? merge_yaml(in_base, kv.second) : YAML::Clone(kv.second);
    }
    return out;
  }
  if (base.IsSequence() && over.IsSequence() && base.size() > 0 && over.size() > 0 && keyed(base) && keyed(over)) {
    YAML::Node out = YAML::Clone(base);
    for (const auto& entry : over) {
      bool paired = false;
      for (std::size_t i = 0; i < out.size() && !paired; ++i)
        if (entry_key(out[i]) == entry_key(entry)) {
          out[i] = merge_yaml(YAML::Node(out[i]), entry);
          paired = true;
        }
      if (!paired) out.push_back(YAML::Clone(entry));
    }
    return out;
  }
  return YAML::Clone(over);
}

namespace {
// yaml-cpp keeps both entries of a key given twice in one mapping and finds
// the first: the second would be silently ignored, so the file is refused.
void reject_duplicate_keys(const YAML::Node& node, const std::string& origin, const std::string& path) {
  if (node.IsMap()) {
    std::map<std::string, int> line_of;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : to_flow_yaml(kv.first);
      const std::string where = path.empty() ? key : path + "." + key;
      const int line = kv.first.Mark().line + 1;
      const auto [it, first] = line_of.emplace(key, line);
      if (!first)
        throw ConfigError(origin + ": key '" + where + "' given twice (lines " + std::to_string(it->second) + " and " +
                          std::to_string(line) + ")");
      reject_duplicate_keys(kv.second, origin, where);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      reject_duplicate_keys(node[i], origin, path + "[" + std::to_string(i) + "]");
  }
}

Config load_extending(const std::string& path, int depth) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  Config c = Config::from_string(text.str(), path);
  const YAML::Node base_name = c.root()["extends"];
  if (!base_name) return c;
  if (!base_name.IsScalar()) c.fail("extends", "must be the path of another file");
  if (depth >= 8) c.fail("extends", "nested more than 8 deep (files extending each other?)");
  const std::string base_file = base_name.as<std::string>();
  const std::filesystem::path base_path = std::filesystem::path(path).parent_path() / base_file;
  Config base;
  try {
    base = load_extending(base_path.string(), depth + 1);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": extends " + base_file + ": " + e.what());
  }
  YAML::Node own = YAML::Clone(c.root());
  own.remove("extends");
  try {
    // errors name both files: a key may come from either
    return Config::from_node(merge_yaml(base.root(), own), path + " (extends " + base_file + ")");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": extends " + base_file + ": cannot merge: " + e.msg);
  }
}
}  // namespace

std::string to_flow_yaml(const YAML::Node& node) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << node;
  return e.c_str();
}

Config Config::load(const std::string& path) { return load_extending(path, 0); }

Config Config::from_node(const YAML::Node& root, const std::string& origin) {
  Config c;
  c.origin_ = origin;
  c.root_ = root;
  return c;
}

Config Config::from_string(const std::string& text, const std::string& origin) {
  Config c;
  c.origin_ = origin;
  try {
    c.root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": invalid YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!c.root_ || c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  if (!c.root_.IsMap()) throw ConfigError(origin + ": the top level must be a mapping");
  reject_duplicate_keys(c.root_, origin, "");
  return c;
}

void Config::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + assignment + ": expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": invalid YAML value: " + e.msg);
  }
  const std::vector<std::string> parts = split_key(key);
  for (const auto& part : parts)
    if (part.empty() || part.find_first_of("[]") != std::string::npos)
      throw ConfigError("--set " + assignment +
                        ": a key of names only (a list element cannot be set: give the whole list)");
  assign(root_, parts, 0, value);
  overrides_.push_back(prefixed(key));
}

bool Config::overridden(const std::string& key) const {
  for (const auto& o : overrides_) {
    const auto within = [](const std::string& a, const std::string& b) {  // a is b or below it
      return a.size() >= b.size() && a.compare(0, b.size(), b) == 0 &&
             (a.size() == b.size() || a[b.size()] == '.' || a[b.size()] == '[');
    };
    if (within(key, o) || within(o, key)) return true;
  }
  return false;
}

YAML::Node Config::node(const std::string& key) const {
  known_->insert(prefixed(key));
  return find(key);
}

YAML::Node Config::find(const std::string& key) const { return lookup(root_, split_key(key), 0); }

YAML::Node Config::use(const std::string& key) const {
  used_->insert(prefixed(key));
  return find(key);
}

bool Config::has(const std::string& key) const {
  known_->insert(prefixed(key));
  return static_cast<bool>(find(key));
}

namespace {
// path or one of its ancestors ("a.b" for "a.b.c", "a" for "a[2].x") was read
bool covered(const std::set<std::string>& used, std::string path) {
  while (true) {
    if (used.count(path)) return true;
    const std::size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos) return false;
    path.resize(cut);
  }
}
void collect_unused(const YAML::Node& node, const std::string& path, const std::set<std::string>& used,
                    const std::set<std::string>& known, std::vector<std::string>& out) {
  if (!path.empty() && covered(used, path)) return;
  if (node.IsMap() && node.size() > 0) {
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : YAML::Dump(kv.first);
      collect_unused(kv.second, path.empty() ? key : path + "." + key, used, known, out);
    }
  } else if (node.IsSequence() && node.size() > 0) {
    // a list none of whose elements was read is named as a whole
    const std::string element = path + "[";
    const auto touched = [&](const std::set<std::string>& keys) {
      const auto it = keys.lower_bound(element);
      return it != keys.end() && it->compare(0, element.size(), element) == 0;
    };
    if (!touched(used) && !touched(known)) {
      out.push_back(path);
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i)
      collect_unused(node[i], path + "[" + std::to_string(i) + "]", used, known, out);
  } else if (!path.empty() && !((node.IsMap() || node.IsSequence()) && known.count(path))) {
    out.push_back(path);  // a value, or an empty list or mapping nobody asked for
  }
}
}  // namespace

std::vector<std::string> Config::unused_keys() const {
  std::vector<std::string> out;
  collect_unused(root_, prefix_, *used_, *known_, out);
  return out;
}

std::string Config::prefixed(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

void Config::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(origin_ + ": key '" + prefixed(key) + "' " + problem);
}

std::vector<double> Config::get_vector(const std::string& key, std::size_t size) const {
  YAML::Node node = use(key);
  if (!node) fail(key, "missing");
  if (!node.IsSequence() || node.size() != size) fail(key, "must be a list of " + std::to_string(size) + " numbers");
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
  c.used_ = used_;
  c.known_ = known_;
  c.overrides_ = overrides_;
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
