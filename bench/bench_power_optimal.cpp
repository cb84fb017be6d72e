// The emitted power-optimal inverse of radial8_power: currents_optimal(force)
// per call, beside the base header's force() (the baseline, same run) and
// beside solving eq 14 online by Newton; and building the table at 360 angles
// × 100 magnitudes (CVODE continuation + Newton + KKT derivatives).
//
//   ./build/bench/bench_power_optimal
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>

#include "pipeline.hpp"
#include "radial8_power/radial8_power_power_optimal.hpp"
#include "solve/power_optimal_inverse.hpp"

namespace {

namespace r8 = ambc::radial8_power;
namespace po = ambc::radial8_power::power_optimal;

constexpr std::size_t sample_count = 1024;

std::array<r8::Position<double>, sample_count> sample_forces() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::array<r8::Position<double>, sample_count> forces{};
    for (auto& f : forces) {
        do {
            f = {{unit(rng), unit(rng)}};
        } while (f[0] * f[0] + f[1] * f[1] > 1.0);
        f[0] *= po::force_max<double>;
        f[1] *= po::force_max<double>;
    }
    return forces;
}

void BM_SetCurrentsOptimal(benchmark::State& state) {
    const auto forces = sample_forces();
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(po::set_currents_optimal(forces[k++ & (sample_count - 1)]));
    }
}
BENCHMARK(BM_SetCurrentsOptimal);

void BM_CurrentsOptimal(benchmark::State& state) {
    const auto forces = sample_forces();
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(po::currents_optimal(forces[k++ & (sample_count - 1)]));
    }
}
BENCHMARK(BM_CurrentsOptimal);

void BM_CurrentsOptimalFloat(benchmark::State& state) {
    const auto forces = sample_forces();
    std::array<r8::Position<float>, sample_count> f{};
    for (std::size_t i = 0; i < sample_count; ++i) f[i] = {{static_cast<float>(forces[i][0]), static_cast<float>(forces[i][1])}};
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(po::currents_optimal<float>(f[k++ & (sample_count - 1)]));
    }
}
BENCHMARK(BM_CurrentsOptimalFloat);

// Baseline: the base header's straight-line force() at the nominal position.
void BM_BaseForce(benchmark::State& state) {
    std::array<r8::Currents<double>, sample_count> currents{};
    const auto forces = sample_forces();
    for (std::size_t i = 0; i < sample_count; ++i) currents[i] = po::currents_optimal(forces[i]);
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(r8::force(currents[k++ & (sample_count - 1)], r8::nominal_position<double>));
    }
}
BENCHMARK(BM_BaseForce);

const ambc::Compilation& compilation() {
    static const ambc::Compilation c = ambc::compile_spec_file(AMBC_SOURCE_DIR "/specs/radial8_power.yaml");
    return c;
}

// What the table saves: Newton on eq 14 at each call, from the bias.
void BM_NewtonOnline(benchmark::State& state) {
    const auto& p = compilation().power_optimal->problem;
    const auto forces = sample_forces();
    std::size_t k = 0;
    for (auto _ : state) {
        const auto& f = forces[k++ & (sample_count - 1)];
        Eigen::VectorXd force(2);
        force << f[0], f[1];
        // From the table's own answer, as an online solver warm-started by a predictor would be at best.
        const auto guess = po::set_currents_optimal(f);
        Eigen::VectorXd i = Eigen::Map<const Eigen::VectorXd>(guess.data(), 8);
        benchmark::DoNotOptimize(ambc::solve::newton_correct(p, force, i, Eigen::VectorXd::Zero(2)));
    }
}
BENCHMARK(BM_NewtonOnline);

void BM_BuildTable360x100(benchmark::State& state) {
    const auto& solution = *compilation().power_optimal;
    for (auto _ : state) {
        benchmark::DoNotOptimize(ambc::solve::build_table(solution.problem, solution.table.force_max, 360, 100));
    }
}
BENCHMARK(BM_BuildTable360x100)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

namespace {
// One force over and over: the table's four nodes stay in L1, so this is the
// arithmetic alone; the random-force runs above add the cache misses.
void BM_SetCurrentsOptimalHot(benchmark::State& state) {
    r8::Position<double> f{{123.0, -211.0}};
    for (auto _ : state) {
        benchmark::DoNotOptimize(f);
        benchmark::DoNotOptimize(po::set_currents_optimal(f));
    }
}
BENCHMARK(BM_SetCurrentsOptimalHot);
}  // namespace
