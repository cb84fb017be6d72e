// `ambc compile specs/radial8.yaml` end to end: process start to files written.
// The baseline is spawning /bin/true the same way, so the ratio is ambc's own cost.
//
//   ./build/bench/bench_compile
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

namespace {

void spawn_true(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(std::system("/bin/true"));
}
BENCHMARK(spawn_true)->Unit(benchmark::kMillisecond);

void ambc_compile_radial8(benchmark::State& state) {
    const std::string command = std::string(AMBC_BINARY) + " compile " + AMBC_SOURCE_DIR +
                                "/specs/radial8.yaml -o /tmp/ambc_bench_compile > /dev/null";
    for (auto _ : state) {
        if (std::system(command.c_str()) != 0) state.SkipWithError("ambc compile failed");
    }
}
BENCHMARK(ambc_compile_radial8)->Unit(benchmark::kMillisecond);

}  // namespace
