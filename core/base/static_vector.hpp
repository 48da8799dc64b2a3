// A vector with a capacity fixed at compile time and storage inside the object: no heap.
// Functions take IVector<T>& so one copy of their code serves every capacity (as ETL does).
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

#include "base/check.hpp"

namespace kestrel {

template <typename T>
class IVector {
  public:
    using value_type = T;
    using iterator = T*;
    using const_iterator = const T*;

    IVector(const IVector&) = delete;
    IVector& operator=(const IVector&) = delete;

    std::size_t size() const { return size_; }
    std::size_t capacity() const { return capacity_; }
    bool empty() const { return size_ == 0; }
    bool full() const { return size_ == capacity_; }

    T* data() { return data_; }
    const T* data() const { return data_; }
    T* begin() { return data_; }
    T* end() { return data_ + size_; }
    const T* begin() const { return data_; }
    const T* end() const { return data_ + size_; }

    T& operator[](std::size_t i) {
        KESTREL_CHECK(i < size_);
        return data_[i];
    }
    const T& operator[](std::size_t i) const {
        KESTREL_CHECK(i < size_);
        return data_[i];
    }
    T& front() { return (*this)[0]; }
    const T& front() const { return (*this)[0]; }
    T& back() { return (*this)[size_ - 1]; }
    const T& back() const { return (*this)[size_ - 1]; }

    // Returns false (and leaves the vector as it was) when full.
    [[nodiscard]] bool push_back(const T& value) { return emplace_back(value); }
    [[nodiscard]] bool push_back(T&& value) { return emplace_back(std::move(value)); }
    template <typename... Args>
    [[nodiscard]] bool emplace_back(Args&&... args) {
        if (full()) return false;
        new (data_ + size_) T(std::forward<Args>(args)...);
        ++size_;
        return true;
    }
    void pop_back() {
        KESTREL_CHECK(size_ > 0);
        --size_;
        data_[size_].~T();
    }
    void clear() {
        while (size_ > 0) pop_back();
    }
    // Keeps order; O(n).
    void erase(std::size_t index) {
        KESTREL_CHECK(index < size_);
        for (std::size_t i = index; i + 1 < size_; ++i) data_[i] = std::move(data_[i + 1]);
        pop_back();
    }
    // Grows with copies of `fill` or shrinks; returns false when n exceeds the capacity.
    [[nodiscard]] bool resize(std::size_t n, const T& fill = T()) {
        if (n > capacity_) return false;
        while (size_ > n) pop_back();
        while (size_ < n) {
            new (data_ + size_) T(fill);
            ++size_;
        }
        return true;
    }
    // Copies as many elements as fit; returns false when some did not.
    [[nodiscard]] bool assign(const IVector& other) {
        if (this == &other) return true;
        clear();
        for (const T& v : other) {
            if (!push_back(v)) return false;
        }
        return true;
    }

  protected:
    IVector(T* data, std::size_t capacity) : data_(data), capacity_(capacity) {}
    ~IVector() = default;

  private:
    T* data_;
    std::size_t size_ = 0;
    std::size_t capacity_;
};

namespace detail {
// A base of its own so the bytes exist before IVector is handed a pointer to them (bases are
// constructed in order; members only after every base).
template <typename T, std::size_t N>
struct StaticVectorBytes {
    alignas(T) unsigned char bytes[N * sizeof(T)];
    T* first() { return reinterpret_cast<T*>(bytes); }
};
}  // namespace detail

template <typename T, std::size_t N>
class StaticVector : private detail::StaticVectorBytes<T, N>, public IVector<T> {
    static_assert(N > 0, "StaticVector needs a capacity");
    using Bytes = detail::StaticVectorBytes<T, N>;

  public:
    StaticVector() : Bytes(), IVector<T>(Bytes::first(), N) {}
    StaticVector(const StaticVector& other) : Bytes(), IVector<T>(Bytes::first(), N) {
        (void)this->assign(other);
    }
    StaticVector& operator=(const StaticVector& other) {
        (void)this->assign(other);
        return *this;
    }
    ~StaticVector() { this->clear(); }
};

}  // namespace kestrel
