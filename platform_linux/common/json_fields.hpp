// Field-checked reading of JSON objects for the JSON files Kestrel reads (the scenario file and
// its `faults` section, the sensor rig): a field error names the dotted path and what was
// expected, as `field `a.b[2].c`: expected ...`. Thrown as FieldError inside the parsers;
// nothing throws past their public functions.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace kestrel::platform::json_fields {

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

// `j` itself, or an "expected an object" error.
inline const nlohmann::json& object_at(const nlohmann::json& j, const std::string& path) {
    if (!j.is_object()) fail(path.empty() ? "(top level)" : path, "expected an object" + got(j));
    return j;
}

// Unknown fields are errors: a typo must not silently become a default.
inline void check_known_fields(const nlohmann::json& obj, const std::string& path,
                               std::initializer_list<const char*> known) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
        bool found = false;
        for (const char* k : known) found = found || it.key() == k;
        if (found) continue;
        std::string list;
        for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
        fail(join(path, it.key()), "unknown field (known here: " + list + ")");
    }
}

}  // namespace kestrel::platform::json_fields
