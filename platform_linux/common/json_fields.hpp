// Field-checked reading of JSON objects for the scenario file and its `faults` section: a field
// error names the dotted path and what was expected, as `field `a.b[2].c`: expected ...`.
// Thrown as FieldError inside the parsers; nothing throws past their public functions.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace kestrel::sim::json_fields {

struct FieldError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

[[noreturn]] inline void fail(const std::string& field, const std::string& what) {
    throw FieldError("field `" + field + "`: " + what);
}

inline std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
}

// ", got <type>", for messages about a value of the wrong type.
inline std::string got(const nlohmann::json& j) { return std::string(", got ") + j.type_name(); }

// The field `key` of `obj`, or a "missing (required: <expected>)" error.
inline const nlohmann::json& require(const nlohmann::json& obj, const char* key,
                                     const std::string& path, const std::string& expected) {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(join(path, key), "missing (required: " + expected + ")");
    return *it;
}

}  // namespace kestrel::sim::json_fields
