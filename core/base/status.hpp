// One error vocabulary for the whole core: functions that can fail return Status or Result<T>.
// Exceptions are compiled out of core/, so failure is always a value the caller must look at.
#pragma once

#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

#include "base/check.hpp"

namespace kestrel {

enum class Status : std::uint8_t {
    kOk = 0,
    kInvalidArgument,   // a parameter or input value outside its domain
    kNotFinite,         // NaN or Inf in an input
    kOutOfOrder,        // timestamp not after the previous one
    kCapacityExceeded,  // a fixed-capacity container or budget is full
    kNotFound,
    kEmpty,
    kParseError,
    kUnknownName,
    kBudgetExhausted,  // a work budget ran out; the result is the best safe answer so far
    kInfeasible,
    kNotReady,
};

// A short stable name for logs and test messages.
const char* to_string(Status status);

template <typename T>
class [[nodiscard]] Result {
  public:
    // Implicit on purpose: `return value;` and `return Status::kX;` both read naturally.
    Result(const T& value) : status_(Status::kOk) { new (&storage_) T(value); }        // NOLINT
    Result(T&& value) : status_(Status::kOk) { new (&storage_) T(std::move(value)); }  // NOLINT
    Result(Status error) : status_(error) {                                            // NOLINT
        KESTREL_CHECK(error != Status::kOk);
    }
    Result(const Result& other) : status_(other.status_) {
        if (other.ok()) new (&storage_) T(*other.ptr());
    }
    Result& operator=(const Result& other) {
        if (this != &other) {
            destroy();
            status_ = other.status_;
            if (other.ok()) new (&storage_) T(*other.ptr());
        }
        return *this;
    }
    ~Result() { destroy(); }

    bool ok() const { return status_ == Status::kOk; }
    Status status() const { return status_; }

    // Reading the value of a failed Result is a programming error, never an input error.
    const T& value() const {
        KESTREL_CHECK(ok());
        return *ptr();
    }
    T& value() {
        KESTREL_CHECK(ok());
        return *ptr();
    }
    T value_or(const T& fallback) const { return ok() ? *ptr() : fallback; }

  private:
    const T* ptr() const { return std::launder(reinterpret_cast<const T*>(&storage_)); }
    T* ptr() { return std::launder(reinterpret_cast<T*>(&storage_)); }
    void destroy() {
        if (ok()) ptr()->~T();
    }

    Status status_;
    alignas(T) unsigned char storage_[sizeof(T)];
};

}  // namespace kestrel
