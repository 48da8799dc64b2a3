// Run-time tunables, generated from the schema in param_list.hpp, and the parser of the
// `name value` parameter-file format. Parsing works on a text buffer; files are the platform's.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/status.hpp"
#include "params/param_list.hpp"

namespace kestrel {

struct Params {
#define KESTREL_PARAM_FIELD(type, name, def, lo, hi, doc) type name = def;
    KESTREL_PARAM_LIST(KESTREL_PARAM_FIELD)
#undef KESTREL_PARAM_FIELD
};

enum class ParamType : std::uint8_t { kInt, kDouble, kBool };

struct ParamSpec {
    const char* name;
    ParamType type;
    double default_value;
    double min_value;
    double max_value;
    const char* description;
};

// The schema, in declaration order.
std::size_t param_count();
const ParamSpec& param_spec(std::size_t index);
// Index of a name, or param_count() when unknown.
std::size_t find_param(const char* name, std::size_t name_length);
// The value of parameter `index` in `params`, as a double (bools as 0/1).
double param_value(const Params& params, std::size_t index);

struct ParamParseError {
    std::size_t line = 0;  // 1-based; 0 when there is no error
    Status status = Status::kOk;
    const char* reason = "";
    char name[48] = {};  // the offending name, truncated
};

// Parses `name value` lines (`#` starts a comment; blank lines allowed) over `params`, which
// keeps its values for names the text does not mention. On the first bad line it stops,
// returns its status and fills `error`; `params` may then hold the lines before it.
Status parse_params(const char* text, std::size_t length, Params& params, ParamParseError& error);

}  // namespace kestrel
