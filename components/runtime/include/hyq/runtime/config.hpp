#pragma once
// YAML configuration with errors that name the file and the key.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyq::runtime {

// Thrown for any configuration problem; what() is one line:
// "<file>: <problem>".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `over` laid over `base`: mappings merge key by key (recursively), lists
// whose entries all have a `name` or an `executable` merge entry by entry
// (an entry of `over` without a partner is appended), anything else is
// replaced by `over`'s.
YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over);

// A node as one line of flow YAML ("{a: [1, 2]}"), as a --set value carries it.
std::string to_flow_yaml(const YAML::Node& node);

class Config {
 public:
  Config() = default;
  // Loads a YAML file; throws ConfigError naming the file on a read or parse
  // error. A file with `extends: OTHER` (a path relative to it) is OTHER with
  // this file's keys laid over it (merge_yaml).
  static Config load(const std::string& path);
  static Config from_string(const std::string& text, const std::string& origin);
  static Config from_node(const YAML::Node& root, const std::string& origin);

  // Applies "a.b.c=value" overrides (value parsed as YAML).
  void apply_override(const std::string& assignment);

  bool has(const std::string& key) const;
  // Typed access to a dotted key; throws ConfigError naming file and key
  // when missing or of the wrong type.
  template <class T>
  T get(const std::string& key) const;
  template <class T>
  T get(const std::string& key, const T& fallback) const;
  // A fixed-size list of numbers.
  std::vector<double> get_vector(const std::string& key, std::size_t size) const;
  std::vector<double> get_vector(const std::string& key, std::size_t size, const std::vector<double>& fallback) const;
  // A sub-tree, keeping the file name for errors.
  Config child(const std::string& key) const;

  // The keys of the file (and overrides) that no get()/get_vector() has read,
  // as dotted paths ("walk.settled.max_L", "phases[1].kind"): a key read
  // counts for everything under it; has() and child() read nothing. Copies
  // and children share one record, so a process's parsers may take
  // children. A process checks this once it has read its configuration
  // (Process::reject_unused_config): a misspelt key, or one meant for
  // another process, stops it at start instead of being silently ignored.
  // An empty list or mapping counts as read once has() or node() has asked
  // for it. Not thread-safe: a process reads its configuration on one thread.
  std::vector<std::string> unused_keys() const;
  // The node at a key, for a caller that walks it itself (the length of a
  // list whose entries it then reads with child()): the key is known, its
  // content is not read by this.
  YAML::Node node(const std::string& key) const;
  // key, or a key above or below it, was set by apply_override (--set).
  bool overridden(const std::string& key) const;

  const std::string& origin() const { return origin_; }
  const YAML::Node& root() const { return root_; }
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

 private:
  YAML::Node find(const std::string& key) const;
  // find() for a read value: records prefixed(key) as used
  YAML::Node use(const std::string& key) const;
  std::string prefixed(const std::string& key) const;
  YAML::Node root_;
  std::shared_ptr<std::set<std::string>> used_ = std::make_shared<std::set<std::string>>();
  std::shared_ptr<std::set<std::string>> known_ = std::make_shared<std::set<std::string>>();  // has(), node()
  std::vector<std::string> overrides_;  // the keys of apply_override
  std::string origin_ = "<none>";
  std::string prefix_;
};

template <class T>
T Config::get(const std::string& key) const {
  YAML::Node node = use(key);
  if (!node) fail(key, "missing");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, "has the wrong type (value '" + YAML::Dump(node) + "')");
  }
}

template <class T>
T Config::get(const std::string& key, const T& fallback) const {
  YAML::Node node = use(key);
  if (!node) return fallback;
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, "has the wrong type (value '" + YAML::Dump(node) + "')");
  }
}

}  // namespace hyq::runtime
