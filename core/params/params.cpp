#include "params/params.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace kestrel {

namespace {

template <typename T>
constexpr ParamType param_type_of() {
    if constexpr (std::is_same_v<T, bool>) {
        return ParamType::kBool;
    } else if constexpr (std::is_same_v<T, int>) {
        return ParamType::kInt;
    } else {
        static_assert(std::is_same_v<T, double>, "parameters are int, double or bool");
        return ParamType::kDouble;
    }
}

constexpr ParamSpec kSpecs[] = {
#define KESTREL_PARAM_SPEC(type, name, def, lo, hi, doc) \
    {#name, param_type_of<type>(), static_cast<double>(def), lo, hi, doc},
    KESTREL_PARAM_LIST(KESTREL_PARAM_SPEC)
#undef KESTREL_PARAM_SPEC
};
constexpr std::size_t kCount = sizeof(kSpecs) / sizeof(kSpecs[0]);

// Defaults must sit inside their own ranges; checked when the core is compiled.
constexpr bool defaults_in_range() {
    for (const ParamSpec& spec : kSpecs) {
        if (spec.default_value < spec.min_value || spec.default_value > spec.max_value) {
            return false;
        }
    }
    return true;
}
static_assert(defaults_in_range(), "a parameter default lies outside its range");

void store(Params& params, std::size_t index, double value) {
    std::size_t i = 0;
#define KESTREL_PARAM_STORE(type, name, def, lo, hi, doc) \
    if (i++ == index) {                                   \
        if constexpr (std::is_same_v<type, bool>) {       \
            params.name = value != 0.0;                   \
        } else {                                          \
            params.name = static_cast<type>(value);       \
        }                                                 \
        return;                                           \
    }
    KESTREL_PARAM_LIST(KESTREL_PARAM_STORE)
#undef KESTREL_PARAM_STORE
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Parses the whole token as a value of `type`.
bool parse_value(ParamType type, const char* begin, const char* end, double& out) {
    const auto length = static_cast<std::size_t>(end - begin);
    if (type == ParamType::kBool) {
        if ((length == 4 && std::memcmp(begin, "true", 4) == 0) || (length == 1 && *begin == '1')) {
            out = 1.0;
            return true;
        }
        if ((length == 5 && std::memcmp(begin, "false", 5) == 0) ||
            (length == 1 && *begin == '0')) {
            out = 0.0;
            return true;
        }
        return false;
    }
    if (type == ParamType::kInt) {
        long long v = 0;
        const auto r = std::from_chars(begin, end, v);
        if (r.ec != std::errc() || r.ptr != end) return false;
        out = static_cast<double>(v);
        return true;
    }
    double v = 0.0;
    const auto r = std::from_chars(begin, end, v);
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return false;
    out = v;
    return true;
}

Status fail(ParamParseError& error, std::size_t line, Status status, const char* reason,
            const char* name, std::size_t name_length) {
    error.line = line;
    error.status = status;
    error.reason = reason;
    const std::size_t n =
        name_length < sizeof(error.name) - 1 ? name_length : sizeof(error.name) - 1;
    std::memcpy(error.name, name, n);
    error.name[n] = '\0';
    return status;
}

}  // namespace

std::size_t param_count() { return kCount; }

const ParamSpec& param_spec(std::size_t index) {
    KESTREL_CHECK(index < kCount);
    return kSpecs[index];
}

std::size_t find_param(const char* name, std::size_t name_length) {
    for (std::size_t i = 0; i < kCount; ++i) {
        if (std::strlen(kSpecs[i].name) == name_length &&
            std::memcmp(kSpecs[i].name, name, name_length) == 0) {
            return i;
        }
    }
    return kCount;
}

double param_value(const Params& params, std::size_t index) {
    std::size_t i = 0;
#define KESTREL_PARAM_READ(type, name, def, lo, hi, doc) \
    if (i++ == index) return static_cast<double>(params.name);
    KESTREL_PARAM_LIST(KESTREL_PARAM_READ)
#undef KESTREL_PARAM_READ
    KESTREL_CHECK(false);
    return 0.0;
}

Status parse_params(const char* text, std::size_t length, Params& params, ParamParseError& error) {
    error = ParamParseError{};
    const char* const end = text + length;
    const char* line_begin = text;
    for (std::size_t line = 1; line_begin < end; ++line) {
        const char* line_end = line_begin;
        while (line_end < end && *line_end != '\n') ++line_end;
        const char* content_end = line_end;
        for (const char* p = line_begin; p < line_end; ++p) {
            if (*p == '#') {
                content_end = p;
                break;
            }
        }
        // Split into at most: name, value, and anything extra (an error).
        const char* tokens[3][2] = {};
        std::size_t token_count = 0;
        const char* p = line_begin;
        while (p < content_end) {
            while (p < content_end && is_space(*p)) ++p;
            if (p == content_end) break;
            const char* token_begin = p;
            while (p < content_end && !is_space(*p)) ++p;
            if (token_count < 3) {
                tokens[token_count][0] = token_begin;
                tokens[token_count][1] = p;
            }
            ++token_count;
        }
        line_begin = line_end + 1;
        if (token_count == 0) continue;

        const char* name = tokens[0][0];
        const auto name_length = static_cast<std::size_t>(tokens[0][1] - tokens[0][0]);
        if (token_count != 2) {
            return fail(error, line, Status::kParseError, "expected `name value`", name,
                        name_length);
        }
        const std::size_t index = find_param(name, name_length);
        if (index == kCount) {
            return fail(error, line, Status::kUnknownName, "unknown parameter", name, name_length);
        }
        const ParamSpec& spec = kSpecs[index];
        double value = 0.0;
        if (!parse_value(spec.type, tokens[1][0], tokens[1][1], value)) {
            const char* reason = spec.type == ParamType::kBool  ? "expected true or false"
                                 : spec.type == ParamType::kInt ? "expected an integer"
                                                                : "expected a finite number";
            return fail(error, line, Status::kParseError, reason, name, name_length);
        }
        if (value < spec.min_value || value > spec.max_value) {
            return fail(error, line, Status::kInvalidArgument, "value outside its range", name,
                        name_length);
        }
        store(params, index, value);
    }
    return Status::kOk;
}

}  // namespace kestrel
