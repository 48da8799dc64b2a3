// Text -> the parameter-file parser. Invariants: an error names a line of the text (1-based, at
// most the number of lines), a reason and the offending name; success leaves every parameter
// inside its schema range (ints integral, doubles finite), and printing the parameters back and
// parsing them again gives the same values; the parse is deterministic.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "fuzz_targets.hpp"
#include "params/params.hpp"

namespace kestrel::fuzz {
namespace {

constexpr const char* kParamsTarget = "params_parser";

void check_in_schema(const Params& params) {
    for (std::size_t i = 0; i < param_count(); ++i) {
        const ParamSpec& spec = param_spec(i);
        const double v = param_value(params, i);
        KESTREL_FUZZ_CHECK(kParamsTarget, std::isfinite(v));
        KESTREL_FUZZ_CHECK(kParamsTarget, v >= spec.min_value && v <= spec.max_value);
        if (spec.type != ParamType::kDouble) KESTREL_FUZZ_CHECK(kParamsTarget, v == std::floor(v));
    }
}

bool same_values(const Params& a, const Params& b) {
    for (std::size_t i = 0; i < param_count(); ++i) {
        if (param_value(a, i) != param_value(b, i)) return false;
    }
    return true;
}

// The parameter file a ground tool would write for `params`.
std::string print(const Params& params) {
    std::string text;
    char line[160];
    for (std::size_t i = 0; i < param_count(); ++i) {
        const ParamSpec& spec = param_spec(i);
        const double v = param_value(params, i);
        if (spec.type == ParamType::kBool) {
            std::snprintf(line, sizeof line, "%s %s\n", spec.name, v != 0.0 ? "true" : "false");
        } else if (spec.type == ParamType::kInt) {
            std::snprintf(line, sizeof line, "%s %lld\n", spec.name, static_cast<long long>(v));
        } else {
            std::snprintf(line, sizeof line, "%s %.17g\n", spec.name, v);
        }
        text += line;
    }
    return text;
}

}  // namespace

int fuzz_params_parser(const std::uint8_t* data, std::size_t size) {
    const char* text = reinterpret_cast<const char*>(data);
    std::size_t lines = 1;
    for (std::size_t i = 0; i < size; ++i) lines += text[i] == '\n' ? 1 : 0;

    Params params;
    ParamParseError error;
    const Status status = parse_params(text, size, params, error);
    check_in_schema(params);  // a failed parse keeps the lines before the bad one: in range too

    Params again;
    ParamParseError error_again;
    KESTREL_FUZZ_CHECK(kParamsTarget, parse_params(text, size, again, error_again) == status);
    KESTREL_FUZZ_CHECK(kParamsTarget, same_values(params, again) && error.line == error_again.line);

    if (status != Status::kOk) {
        KESTREL_FUZZ_CHECK(kParamsTarget, error.status == status);
        KESTREL_FUZZ_CHECK(kParamsTarget, error.line >= 1 && error.line <= lines);
        KESTREL_FUZZ_CHECK(kParamsTarget, error.reason != nullptr && error.reason[0] != '\0');
        KESTREL_FUZZ_CHECK(kParamsTarget,
                           std::memchr(error.name, '\0', sizeof error.name) != nullptr);
        return 0;
    }
    KESTREL_FUZZ_CHECK(kParamsTarget, error.line == 0 && error.status == Status::kOk);

    const std::string printed = print(params);
    Params reparsed;
    ParamParseError reparse_error;
    KESTREL_FUZZ_CHECK(kParamsTarget, parse_params(printed.data(), printed.size(), reparsed,
                                                   reparse_error) == Status::kOk);
    KESTREL_FUZZ_CHECK(kParamsTarget, same_values(params, reparsed));
    return 0;
}

}  // namespace kestrel::fuzz
