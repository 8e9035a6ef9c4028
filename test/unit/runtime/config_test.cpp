// hyq::runtime::Config: loading, typed access, overrides, and errors that
// name the file and the full dotted key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <string>

#include "hyq/runtime/config.hpp"

using hyq::runtime::Config;
using hyq::runtime::ConfigError;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

// The message of the ConfigError that f throws ("" if none is thrown).
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return "";
}

// A temporary file removed at scope exit.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& text) {
    char name[] = "/tmp/hyq_config_test_XXXXXX";
    const int fd = mkstemp(name);
    if (fd >= 0) close(fd);
    path = name;
    std::ofstream(path) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
};

}  // namespace

// ---- load / from_string -------------------------------------------------

TEST(ConfigLoad, ReadsAFile) {
  TempFile f("a:\n  b: 2.5\nname: hyq\n");
  const Config c = Config::load(f.path);
  EXPECT_EQ(c.origin(), f.path);
  EXPECT_DOUBLE_EQ(c.get<double>("a.b"), 2.5);
  EXPECT_EQ(c.get<std::string>("name"), "hyq");
}

TEST(ConfigLoad, MissingFileNamesTheFile) {
  const std::string path = "/nonexistent_dir_hyq/missing.yaml";
  const std::string msg = config_error([&] { Config::load(path); });
  EXPECT_THAT(msg, StartsWith(path + ": "));
}

TEST(ConfigLoad, InvalidYamlInFileNamesFileAndLine) {
  // line 3 holds the error: an unexpected ':' inside a plain scalar at a deeper indent
  TempFile f("a: 1\nb: 2\n  c: 3\n");
  const std::string msg = config_error([&] { Config::load(f.path); });
  EXPECT_THAT(msg, StartsWith(f.path + ": "));
  EXPECT_THAT(msg, HasSubstr("line 3"));
}

TEST(ConfigFromString, InvalidYamlNamesOriginAndLine) {
  // an unterminated flow sequence opened on line 2, a key at line 4 is then illegal
  const std::string msg = config_error([] { Config::from_string("x: 1\ny: 2\nz: {a: 1\n", "bad.yaml"); });
  EXPECT_THAT(msg, StartsWith("bad.yaml: "));
  EXPECT_THAT(msg, HasSubstr("invalid YAML at line "));
}

TEST(ConfigFromString, ErrorLineNumberIsOneBased) {
  // a tab-free duplicate-indent error on the very first line
  const std::string msg = config_error([] { Config::from_string("a: b: c\n", "first.yaml"); });
  EXPECT_THAT(msg, StartsWith("first.yaml: "));
  EXPECT_THAT(msg, HasSubstr("line 1,"));
}

TEST(ConfigFromString, SequenceTopLevelIsRejectedNamingOrigin) {
  const std::string msg = config_error([] { Config::from_string("- 1\n- 2\n", "list.yaml"); });
  EXPECT_THAT(msg, StartsWith("list.yaml: "));
  EXPECT_THAT(msg, HasSubstr("mapping"));
}

TEST(ConfigFromString, ScalarTopLevelIsRejectedNamingOrigin) {
  const std::string msg = config_error([] { Config::from_string("42\n", "scalar.yaml"); });
  EXPECT_THAT(msg, StartsWith("scalar.yaml: "));
}

TEST(ConfigFromString, EmptyTextIsAnEmptyMapping) {
  const Config c = Config::from_string("", "empty.yaml");
  EXPECT_FALSE(c.has("anything"));
  EXPECT_TRUE(c.root().IsMap());
}

// ---- get<T> ---------------------------------------------------------------

TEST(ConfigGet, ReadsNestedTypedValues) {
  const Config c = Config::from_string("a: {b: {c: 3, d: true, e: text}}\n", "t.yaml");
  EXPECT_EQ(c.get<int>("a.b.c"), 3);
  EXPECT_TRUE(c.get<bool>("a.b.d"));
  EXPECT_EQ(c.get<std::string>("a.b.e"), "text");
  EXPECT_TRUE(c.has("a.b"));
  EXPECT_FALSE(c.has("a.x"));
}

TEST(ConfigGet, MissingKeyNamesFileAndDottedKey) {
  const Config c = Config::from_string("a: {b: {c: 3}}\n", "t.yaml");
  const std::string msg = config_error([&] { c.get<double>("a.b.zz"); });
  EXPECT_THAT(msg, StartsWith("t.yaml: "));
  EXPECT_THAT(msg, HasSubstr("'a.b.zz'"));
  EXPECT_THAT(msg, HasSubstr("missing"));
}

TEST(ConfigGet, KeyBelowAScalarIsMissing) {
  const Config c = Config::from_string("a: 1\n", "t.yaml");
  EXPECT_FALSE(c.has("a.b"));
  EXPECT_THAT(config_error([&] { c.get<double>("a.b"); }), HasSubstr("'a.b'"));
}

TEST(ConfigGet, WrongTypeNamesFileAndDottedKey) {
  const Config c = Config::from_string("a: {b: hello}\n", "t.yaml");
  const std::string msg = config_error([&] { c.get<double>("a.b"); });
  EXPECT_THAT(msg, StartsWith("t.yaml: "));
  EXPECT_THAT(msg, HasSubstr("'a.b'"));
  EXPECT_THAT(msg, HasSubstr("wrong type"));
}

TEST(ConfigGet, FractionIsTheWrongTypeForAnInt) {
  const Config c = Config::from_string("n: 1.5\n", "t.yaml");
  EXPECT_THAT(config_error([&] { c.get<int>("n"); }), HasSubstr("'n'"));
}

TEST(ConfigGet, FallbackOnlyWhenMissing) {
  const Config c = Config::from_string("a: {b: hello}\n", "t.yaml");
  EXPECT_DOUBLE_EQ(c.get<double>("a.none", 7.5), 7.5);
  EXPECT_THAT(config_error([&] { c.get<double>("a.b", 7.5); }), HasSubstr("'a.b'"));
}

TEST(ConfigChild, ErrorsGiveTheFullDottedKey) {
  const Config c = Config::from_string("a: {b: {c: x}}\n", "child.yaml");
  const Config b = c.child("a").child("b");
  EXPECT_EQ(b.origin(), "child.yaml");
  const std::string missing = config_error([&] { b.get<double>("zz"); });
  EXPECT_THAT(missing, StartsWith("child.yaml: "));
  EXPECT_THAT(missing, HasSubstr("'a.b.zz'"));
  const std::string wrong = config_error([&] { b.get<double>("c"); });
  EXPECT_THAT(wrong, HasSubstr("'a.b.c'"));
}

TEST(ConfigChild, MissingChildIsEmpty) {
  const Config c = Config::from_string("a: 1\n", "t.yaml");
  const Config none = c.child("nothing");
  EXPECT_FALSE(none.has("x"));
  EXPECT_THAT(config_error([&] { none.get<int>("x"); }), HasSubstr("'nothing.x'"));
}

TEST(ConfigChild, ChildOfAScalarThrows) {
  const Config c = Config::from_string("a: 1\n", "t.yaml");
  const std::string msg = config_error([&] { c.child("a"); });
  EXPECT_THAT(msg, StartsWith("t.yaml: "));
  EXPECT_THAT(msg, HasSubstr("'a'"));
}

// ---- get_vector -------------------------------------------------------------

TEST(ConfigGetVector, ReadsAListOfNumbers) {
  const Config c = Config::from_string("v: [1, 2.5, -3]\n", "t.yaml");
  EXPECT_EQ(c.get_vector("v", 3), (std::vector<double>{1, 2.5, -3}));
}

TEST(ConfigGetVector, WrongSizeNamesFileKeyAndSize) {
  const Config c = Config::from_string("g: {v: [1, 2]}\n", "vec.yaml");
  const std::string msg = config_error([&] { c.get_vector("g.v", 3); });
  EXPECT_THAT(msg, StartsWith("vec.yaml: "));
  EXPECT_THAT(msg, HasSubstr("'g.v'"));
  EXPECT_THAT(msg, HasSubstr("3"));
}

TEST(ConfigGetVector, NonNumericItemThrows) {
  const Config c = Config::from_string("v: [1, x, 3]\n", "t.yaml");
  EXPECT_THAT(config_error([&] { c.get_vector("v", 3); }), HasSubstr("'v'"));
}

TEST(ConfigGetVector, ScalarIsNotAList) {
  const Config c = Config::from_string("v: 1\n", "t.yaml");
  EXPECT_THAT(config_error([&] { c.get_vector("v", 1); }), HasSubstr("'v'"));
}

TEST(ConfigGetVector, MissingNamesKeyThroughChild) {
  const Config c = Config::from_string("a: {b: 1}\n", "t.yaml");
  EXPECT_THAT(config_error([&] { c.child("a").get_vector("v", 2); }), HasSubstr("'a.v'"));
}

TEST(ConfigGetVector, FallbackOnlyWhenMissing) {
  const Config c = Config::from_string("v: [1]\n", "t.yaml");
  EXPECT_EQ(c.get_vector("w", 2, {4, 5}), (std::vector<double>{4, 5}));
  EXPECT_THROW(c.get_vector("v", 2, {4, 5}), ConfigError);
}

// ---- apply_override -----------------------------------------------------------

TEST(ConfigOverride, CreatesNestedKeys) {
  Config c = Config::from_string("", "t.yaml");
  c.apply_override("a.b.c=1.5");
  EXPECT_DOUBLE_EQ(c.get<double>("a.b.c"), 1.5);
  EXPECT_TRUE(c.root()["a"]["b"].IsMap());
}

TEST(ConfigOverride, ReplacesAnExistingValueAndKeepsSiblings) {
  Config c = Config::from_string("a: {b: 1, c: 3}\nd: 4\n", "t.yaml");
  c.apply_override("a.b=2");
  EXPECT_DOUBLE_EQ(c.get<double>("a.b"), 2.0);
  EXPECT_DOUBLE_EQ(c.get<double>("a.c"), 3.0);
  EXPECT_DOUBLE_EQ(c.get<double>("d"), 4.0);
}

TEST(ConfigOverride, ReplacesAScalarByAMapping) {
  Config c = Config::from_string("a: 1\n", "t.yaml");
  c.apply_override("a.b=2");
  EXPECT_DOUBLE_EQ(c.get<double>("a.b"), 2.0);
}

TEST(ConfigOverride, ValueIsParsedAsYaml) {
  Config c = Config::from_string("", "t.yaml");
  c.apply_override("v=[1, 2, 3]");
  c.apply_override("m={x: 7}");
  c.apply_override("flag=true");
  c.apply_override("s=hello world");
  EXPECT_EQ(c.get_vector("v", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(c.get<int>("m.x"), 7);
  EXPECT_TRUE(c.get<bool>("flag"));
  EXPECT_EQ(c.get<std::string>("s"), "hello world");
}

TEST(ConfigOverride, ValueMayContainEquals) {
  Config c = Config::from_string("", "t.yaml");
  c.apply_override("expr=a=b");
  EXPECT_EQ(c.get<std::string>("expr"), "a=b");
}

TEST(ConfigOverride, MalformedAssignmentsThrow) {
  Config c = Config::from_string("", "t.yaml");
  EXPECT_THROW(c.apply_override("no_equals_sign"), ConfigError);
  EXPECT_THROW(c.apply_override("=1"), ConfigError);
  EXPECT_THROW(c.apply_override("a=[1, 2"), ConfigError);
  EXPECT_FALSE(c.has("a"));
}

TEST(ConfigListIndex, ChildOfAListElementKeepsTheFileAndThePath) {
  const auto c = Config::from_string("keyframes:\n  - {t: 1.0}\n  - {t: 2.5, trunk: [1, 2]}\n", "script.yaml");
  EXPECT_DOUBLE_EQ(c.get<double>("keyframes[1].t"), 2.5);
  const Config k = c.child("keyframes[1]");
  EXPECT_DOUBLE_EQ(k.get<double>("t"), 2.5);
  EXPECT_FALSE(c.has("keyframes[2]"));
  EXPECT_FALSE(c.has("keyframes[x]"));
  try {
    k.get_vector("trunk", 6);
    FAIL() << "expected a ConfigError";
  } catch (const hyq::runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("script.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("keyframes[1].trunk"), std::string::npos) << e.what();
  }
}

namespace {

std::string basename_of(const std::string& path) { return path.substr(path.rfind('/') + 1); }

}  // namespace

TEST(ConfigExtends, MapsMergeAndTheExtendingFileWins) {
  TempFile base("name: base\nduration_s: 30\nmetrics: {settle_s: 2.0, fall_height_m: 0.3}\n");
  TempFile variant("extends: " + basename_of(base.path) + "\nname: variant\nmetrics: {settle_s: 1.0}\n");
  const Config c = Config::load(variant.path);
  EXPECT_EQ(c.get<std::string>("name"), "variant");
  EXPECT_EQ(c.get<double>("duration_s"), 30.0);
  EXPECT_EQ(c.get<double>("metrics.settle_s"), 1.0);
  EXPECT_EQ(c.get<double>("metrics.fall_height_m"), 0.3);
  EXPECT_FALSE(c.has("extends"));
  // an error names both files: the key may come from either
  const std::string msg = config_error([&] { c.get<int>("metrics.no_such_key"); });
  EXPECT_THAT(msg, StartsWith(variant.path + " (extends " + basename_of(base.path) + ")"));
  EXPECT_THAT(msg, HasSubstr("metrics.no_such_key"));
}

TEST(ConfigExtends, AnEmptyListReplacesTheBasesList) {
  TempFile base("processes:\n  - {executable: hyq_sim}\n");
  TempFile variant("extends: " + basename_of(base.path) + "\nprocesses: []\n");
  EXPECT_EQ(Config::load(variant.path).root()["processes"].size(), 0u);
}

TEST(ConfigExtends, ProcessListsMergeByNameOrExecutableAndNewEntriesAreAppended) {
  TempFile base(
      "processes:\n"
      "  - {executable: hyq_recorder}\n"
      "  - {executable: hyq_sim, config: sim.yaml, nice: -10}\n"
      "  - {executable: hyq_joint_impedance, name: impedance_a}\n");
  TempFile variant("extends: " + basename_of(base.path) +
                   "\nprocesses:\n"
                   "  - {executable: hyq_sim, set: {noise.enabled: true}}\n"
                   "  - {executable: hyq_joint_impedance, name: impedance_b}\n");
  const Config c = Config::load(variant.path);
  const YAML::Node p = c.root()["processes"];
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0]["executable"].as<std::string>(), "hyq_recorder");
  EXPECT_EQ(p[1]["config"].as<std::string>(), "sim.yaml");  // kept from the base
  EXPECT_EQ(p[1]["nice"].as<int>(), -10);
  EXPECT_TRUE(p[1]["set"]["noise.enabled"].as<bool>());  // added by the variant
  EXPECT_EQ(p[2]["name"].as<std::string>(), "impedance_a");
  EXPECT_EQ(p[3]["name"].as<std::string>(), "impedance_b");  // no partner: appended
}

TEST(ConfigExtends, ListsWithoutKeysAreReplaced) {
  TempFile base("timeline:\n  - {at_s: 1.0, force: 2.0}\n  - {at_s: 5.0, force: 3.0}\nq: [1, 2, 3]\n");
  TempFile variant("extends: " + basename_of(base.path) + "\ntimeline:\n  - {at_s: 9.0, force: 5.0}\nq: [4]\n");
  const Config c = Config::load(variant.path);
  ASSERT_EQ(c.root()["timeline"].size(), 1u);
  EXPECT_EQ(c.get<double>("timeline[0].at_s"), 9.0);
  EXPECT_EQ(c.root()["q"].size(), 1u);
}

TEST(ConfigExtends, AChainOfFilesMerges) {
  TempFile a("x: 1\ny: 1\nz: 1\n");
  TempFile b("extends: " + basename_of(a.path) + "\ny: 2\n");
  TempFile c("extends: " + basename_of(b.path) + "\nz: 3\n");
  const Config cfg = Config::load(c.path);
  EXPECT_EQ(cfg.get<int>("x"), 1);
  EXPECT_EQ(cfg.get<int>("y"), 2);
  EXPECT_EQ(cfg.get<int>("z"), 3);
}

TEST(ConfigExtends, AMissingBaseNamesTheBaseFile) {
  TempFile variant("extends: hyq_no_such_base.yaml\nname: x\n");
  const std::string msg = config_error([&] { Config::load(variant.path); });
  EXPECT_THAT(msg, StartsWith(variant.path + ": extends hyq_no_such_base.yaml: "));
  EXPECT_THAT(msg, HasSubstr("hyq_no_such_base.yaml: cannot open the file"));
}

TEST(ConfigExtends, FilesExtendingEachOtherAreRejectedNamingTheKey) {
  TempFile a("x: 1\n");
  TempFile b("extends: " + basename_of(a.path) + "\n");
  std::ofstream(a.path) << "extends: " << basename_of(b.path) << "\n";
  const std::string msg = config_error([&] { Config::load(a.path); });
  EXPECT_THAT(msg, HasSubstr("extends"));
  EXPECT_THAT(msg, HasSubstr("deep"));
}

TEST(ConfigExtends, ABadExtendsValueNamesTheFileAndTheKey) {
  TempFile variant("extends: [a, b]\n");
  const std::string msg = config_error([&] { Config::load(variant.path); });
  EXPECT_THAT(msg, StartsWith(variant.path));
  EXPECT_THAT(msg, HasSubstr("extends"));
}

// ---- unused keys --------------------------------------------------------

TEST(ConfigUnusedKeys, KeysNoGetHasReadAreListedWithTheirDottedPaths) {
  const auto c = Config::from_string("a: 1\nwalk:\n  step_m: 0.2\n  setled: {max_L: 1}\nextra: [1, 2]\n", "m.yaml");
  // (a list none of whose elements is read is named as a whole)
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"a", "walk.step_m", "walk.setled.max_L", "extra"}));
  c.get<int>("a");
  const Config w = c.child("walk");  // a child reads nothing itself
  EXPECT_EQ(w.get<double>("step_m"), 0.2);
  c.get_vector("extra", 2);
  // the misspelt key is what is left, read through the child or not
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"walk.setled.max_L"}));
  EXPECT_EQ(w.unused_keys(), (std::vector<std::string>{"walk.setled.max_L"}));
}

TEST(ConfigUnusedKeys, HasAndAFallbackGetOfAMissingKeyReadNothingThatIsThere) {
  const auto c = Config::from_string("walk: {step_m: 0.2}\n", "m.yaml");
  EXPECT_TRUE(c.has("walk"));
  EXPECT_EQ(c.get<double>("distance_m", 1.0), 1.0);
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"walk.step_m"}));
}

TEST(ConfigUnusedKeys, AValueReadWholeCoversEverythingUnderIt) {
  const auto c = Config::from_string(
      "phases:\n  - {kind: balance, y_h: [[0, 1], [2, 3]]}\n  - {kind: lift_off}\n"
      "posture: {q: [1, 2]}\n",
      "m.yaml");
  c.get<std::string>("phases[0].kind");
  c.get_vector("phases[0].y_h[0]", 2);
  c.get<YAML::Node>("posture");
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"phases[0].y_h[1]", "phases[1].kind"}));
}

TEST(ConfigUnusedKeys, AnOverrideOfAKeyThatIsNeverReadIsListed) {
  auto c = Config::from_string("walk: {step_m: 0.2}\n", "m.yaml");
  c.apply_override("settled.max_external_moment=1.0");  // meant for walk.settled
  c.get<double>("walk.step_m");
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"settled.max_external_moment"}));
}

TEST(ConfigUnusedKeys, AnEmptyListOrMappingIsUnusedUntilAskedFor) {
  const auto c = Config::from_string("keyframes: []\nsways: []\nnotes: {}\n", "p.yaml");
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"keyframes", "sways", "notes"}));
  EXPECT_EQ(c.node("keyframes").size(), 0u);
  EXPECT_FALSE(c.has("sways[0]"));  // asking for an element says nothing of the list
  EXPECT_TRUE(c.has("notes"));
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"sways"}));
}

TEST(ConfigUnusedKeys, CopiesAndChildrenOfChildrenShareTheRecord) {
  const auto c = Config::from_string("a: {b: {x: 1, y: 2}}\n", "m.yaml");
  const Config copy = c;  // NOLINT(performance-unnecessary-copy-initialization): the copy is the point
  EXPECT_EQ(copy.child("a").child("b").get<int>("x"), 1);
  EXPECT_EQ(c.unused_keys(), (std::vector<std::string>{"a.b.y"}));
}

TEST(ConfigOverride, AListElementCannotBeSetAndTheKeysOfOverridesAreKnown) {
  auto c = Config::from_string("phases: [{duration_s: 1.0}]\nwalk: {step_m: 0.2}\n", "m.yaml");
  // it would create a key "phases[0]" beside the list and change nothing
  EXPECT_THAT(config_error([&] { c.apply_override("phases[0].duration_s=2"); }), HasSubstr("give the whole list"));
  c.apply_override("walk.setled.max_L=1");
  EXPECT_TRUE(c.overridden("walk.setled.max_L"));
  EXPECT_TRUE(c.overridden("walk.setled"));
  EXPECT_FALSE(c.overridden("walk.step_m"));
  EXPECT_FALSE(c.overridden("walk.settled.max_L"));
}

TEST(ConfigDuplicateKeys, AKeyGivenTwiceIsRefusedWithBothLines) {
  try {
    Config::from_string("a: 1\nb:\n  c: 2\n  d: 3\n  c: 4\n", "dup.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "dup.yaml: key 'b.c' given twice (lines 3 and 5)");
  }
  try {
    Config::from_string("list:\n  - {x: 1, x: 2}\n", "dup.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'list[0].x' given twice"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Config::from_string("a: 1\nb: {a: 2}\n", "ok.yaml"));  // the same name at two levels
}
