// Open-addressing hash map (linear probing, backward-shift deletion) with N slots inside the
// object. It refuses inserts past 3/4 load so probe lengths stay short and bounded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace kestrel {

// splitmix64's finalizer: cheap, and good enough to spread voxel or node keys.
inline std::uint64_t mix_hash(std::uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return x;
}

template <typename K>
struct IntegerHash {
    static_assert(std::is_integral_v<K>, "IntegerHash needs an integer key");
    std::uint64_t operator()(K key) const { return mix_hash(static_cast<std::uint64_t>(key)); }
};

template <typename K, typename V, std::size_t N, typename Hash = IntegerHash<K>>
class FixedHashMap {
    static_assert(N >= 4 && (N & (N - 1)) == 0, "FixedHashMap slot count must be a power of two");

  public:
    static constexpr std::size_t slot_count() { return N; }
    static constexpr std::size_t max_size() { return N - N / 4; }
    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }

    void clear() {
        occupied_.fill(false);
        size_ = 0;
    }

    // Inserts or overwrites. Returns nullptr when the key is new and the map is at max_size().
    V* insert(const K& key, const V& value) {
        std::size_t slot = home(key);
        while (occupied_[slot]) {
            if (keys_[slot] == key) {
                values_[slot] = value;
                return &values_[slot];
            }
            slot = next(slot);
        }
        if (size_ >= max_size()) return nullptr;
        occupied_[slot] = true;
        keys_[slot] = key;
        values_[slot] = value;
        ++size_;
        return &values_[slot];
    }

    V* find(const K& key) {
        const std::size_t slot = locate(key);
        return slot == N ? nullptr : &values_[slot];
    }
    const V* find(const K& key) const {
        const std::size_t slot = locate(key);
        return slot == N ? nullptr : &values_[slot];
    }
    bool contains(const K& key) const { return locate(key) != N; }

    bool erase(const K& key) {
        std::size_t hole = locate(key);
        if (hole == N) return false;
        occupied_[hole] = false;
        --size_;
        // Shift later members of the probe run back so lookups never stop at a false gap.
        for (std::size_t slot = next(hole); occupied_[slot]; slot = next(slot)) {
            const std::size_t ideal = home(keys_[slot]);
            if (distance(ideal, slot) >= distance(hole, slot)) {
                keys_[hole] = keys_[slot];
                values_[hole] = values_[slot];
                occupied_[hole] = true;
                occupied_[slot] = false;
                hole = slot;
            }
        }
        return true;
    }

    // Visits every entry in slot order (deterministic for a given insertion history).
    template <typename Visitor>
    void for_each(Visitor&& visit) const {
        for (std::size_t slot = 0; slot < N; ++slot) {
            if (occupied_[slot]) visit(keys_[slot], values_[slot]);
        }
    }

  private:
    std::size_t home(const K& key) const {
        return static_cast<std::size_t>(hash_(key) & static_cast<std::uint64_t>(N - 1));
    }
    static std::size_t next(std::size_t slot) { return (slot + 1) & (N - 1); }
    static std::size_t distance(std::size_t from, std::size_t to) { return (to - from) & (N - 1); }
    std::size_t locate(const K& key) const {
        for (std::size_t slot = home(key); occupied_[slot]; slot = next(slot)) {
            if (keys_[slot] == key) return slot;
        }
        return N;
    }

    std::array<K, N> keys_{};
    std::array<V, N> values_{};
    std::array<bool, N> occupied_{};
    std::size_t size_ = 0;
    Hash hash_{};
};

}  // namespace kestrel
