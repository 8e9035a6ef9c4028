#pragma once
// Self-contained OMG IDL text of each topic type (includes inlined), keyed by
// the type's fully qualified name, e.g. "hyq::msg::JointState". nullptr when
// unknown. Generated from idl/ at build time.
namespace hyq::msgs {
const char* idl_schema(const char* type_name);
}
