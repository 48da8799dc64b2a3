// The `base` suite: per-operation cost of the fixed-capacity containers, through Google
// Benchmark, repeated so medians are reported rather than single runs.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <iomanip>
#include <map>

#include "base/bounded_heap.hpp"
#include "base/fixed_hash_map.hpp"
#include "base/object_pool.hpp"
#include "base/ring_buffer.hpp"
#include "base/rng.hpp"
#include "base/static_vector.hpp"
#include "suites.hpp"

namespace kestrel::bench {

namespace {

constexpr int kRepetitions = 7;

void bm_ring_buffer(benchmark::State& state) {
    static RingBuffer<double, 64> ring;
    double x = 0.0;
    for (auto _ : state) {
        ring.push_overwrite(x);
        x += 1.0;
        benchmark::DoNotOptimize(ring.front());
    }
}

void bm_heap_push_pop(benchmark::State& state) {
    static BoundedHeap<std::uint64_t, 4096> heap;
    Rng rng(1);
    for (int i = 0; i < 2048; ++i) (void)heap.push(rng.next_u64());
    for (auto _ : state) {
        const std::uint64_t v = heap.pop();
        (void)heap.push(v + rng.next_u64() % 1024);
    }
    heap.clear();
}

void bm_hash_insert_find(benchmark::State& state) {
    static FixedHashMap<std::int64_t, std::uint32_t, 65536> map;
    map.clear();
    Rng rng(2);
    std::int64_t key = 0;
    for (auto _ : state) {
        if (map.size() >= map.max_size()) map.clear();
        key = static_cast<std::int64_t>(rng.next_u64() >> 20);
        map.insert(key, 1U);
        benchmark::DoNotOptimize(map.find(key));
    }
}

void bm_pool_acquire_release(benchmark::State& state) {
    static ObjectPool<std::uint64_t, 4096> pool;
    for (auto _ : state) {
        const auto index = pool.acquire();
        benchmark::DoNotOptimize(index);
        pool.release(index);
    }
}

void bm_rng_normal(benchmark::State& state) {
    Rng rng(3);
    for (auto _ : state) benchmark::DoNotOptimize(rng.normal());
}

// Collects the median aggregate of every benchmark instead of printing Google Benchmark's table.
class MedianCollector : public benchmark::BenchmarkReporter {
  public:
    bool ReportContext(const Context&) override { return true; }
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& run : runs) {
            const double ns = run.GetAdjustedRealTime();  // per iteration, in the run's unit
            if (run.run_type != Run::RT_Aggregate) {
                samples[run.run_name.function_name].push_back(ns);
            } else if (run.aggregate_name == "median") {
                medians[run.run_name.function_name] = ns;
            }
        }
    }
    std::map<std::string, std::vector<double>> samples;
    std::map<std::string, double> medians;
};

}  // namespace

int run_base_suite(const SuiteArgs& args, nlohmann::json& rows) {
    benchmark::RegisterBenchmark("ring_buffer_push_overwrite", bm_ring_buffer)
        ->Unit(benchmark::kNanosecond);
    benchmark::RegisterBenchmark("bounded_heap_pop_push", bm_heap_push_pop);
    benchmark::RegisterBenchmark("fixed_hash_map_insert_find", bm_hash_insert_find);
    benchmark::RegisterBenchmark("object_pool_acquire_release", bm_pool_acquire_release);
    benchmark::RegisterBenchmark("rng_normal", bm_rng_normal);
    std::string repetitions = "--benchmark_repetitions=" + std::to_string(kRepetitions);
    std::string min_time = "--benchmark_min_time=0.05";
    char* argv[] = {const_cast<char*>("kestrel_bench"), repetitions.data(), min_time.data()};
    int argc = 3;
    benchmark::Initialize(&argc, argv);
    MedianCollector collector;
    benchmark::RunSpecifiedBenchmarks(&collector);
    benchmark::Shutdown();

    std::ostream& text = *args.text;
    text << std::left << std::setw(32) << "operation" << std::right << std::setw(14) << "median ns"
         << std::setw(14) << "min ns" << std::setw(14) << "max ns"
         << "\n";
    for (const auto& [name, median] : collector.medians) {
        const auto& s = collector.samples[name];
        const double lo = s.empty() ? median : *std::min_element(s.begin(), s.end());
        const double hi = s.empty() ? median : *std::max_element(s.begin(), s.end());
        text << std::left << std::setw(32) << name << std::right << std::fixed
             << std::setprecision(2) << std::setw(14) << median << std::setw(14) << lo
             << std::setw(14) << hi << "\n";
        rows.push_back({{"operation", name},
                        {"op_ns_median", median},
                        {"op_ns_min", lo},
                        {"op_ns_max", hi},
                        {"repetitions", kRepetitions}});
    }
    return 0;
}

}  // namespace kestrel::bench
