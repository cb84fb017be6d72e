// The emitted power-optimal inverse of radial8_power: currents_optimal(force)
// per call, beside the base header's force() (the baseline, same run), beside
// the previous version of each look-up (copies below, same tables, same
// forces: read the ratios *Previous / * of one run) and beside solving eq 14 online by Newton; and building the
// table at 360 angles × 100 magnitudes (CVODE continuation + Newton + KKT
// derivatives); and the flux-limited table's look-up and build.
//
//   ./build/bench/bench_power_optimal --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// bench_power_optimal_native is this file built with -march=native (the
// header as firmware compiled for its processor would run it).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "pipeline.hpp"
#include "radial8_power/radial8_power_power_optimal.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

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

void BM_CoilCurrentsOptimal(benchmark::State& state) {
    const auto forces = sample_forces();
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(po::coil_currents_optimal(forces[k++ & (sample_count - 1)]));
    }
}
BENCHMARK(BM_CoilCurrentsOptimal);

void BM_CurrentsOptimal(benchmark::State& state) {
    const auto forces = sample_forces();
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(po::currents_optimal(forces[k++ & (sample_count - 1)]));
    }
}
BENCHMARK(BM_CurrentsOptimal);

// The flux-limited table (4 × 4 Lagrange nodes in one of 40 angle segments),
// at forces out to 1.7 × force_max = 680 N, within every direction's capacity.
void BM_CurrentsFluxLimited(benchmark::State& state) {
    auto forces = sample_forces();
    for (auto& f : forces) {
        f[0] *= 1.7;
        f[1] *= 1.7;
    }
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(po::flux_limited::currents(forces[k++ & (sample_count - 1)]));
    }
}
BENCHMARK(BM_CurrentsFluxLimited);

const ambc::Compilation& compilation();

// Building the flux-limited table: corners, nodes, refinement, dense check.
void BM_BuildFluxLimitedTable(benchmark::State& state) {
    const auto& c = compilation();
    const auto flux = ambc::solve::flux_map(c.model, c.nominal);
    for (auto _ : state) {
        benchmark::DoNotOptimize(ambc::solve::build_flux_limited_table(c.power_optimal->problem, flux, 48, 24, 2250.0));
    }
}
BENCHMARK(BM_BuildFluxLimitedTable)->Unit(benchmark::kMillisecond)->Iterations(2);

// The previous emitted look-ups, verbatim (ambc/interpolation.hpp and the
// template at 776a838): 16 products of the Hermite weights, each added into
// out[] in turn (a chain of 16 additions per output), the flux-limited
// look-up's 16 Lagrange products likewise, and the base header's dense K_coils
// products for the currents the table does not hold; the Hermite weights and
// the Lagrange stencil as that file had them (in power form, since factored).
namespace previous {

using ambc::detail::cell_index;
using ambc::detail::diamond_angle;

template <typename T>
constexpr ambc::detail::HermiteWeights<T> hermite_weights(T t) noexcept {
    const T t2 = t * t;
    const T t3 = t2 * t;
    return {T(2) * t3 - T(3) * t2 + T(1), t3 - T(2) * t2 + t, T(3) * t2 - T(2) * t3, t3 - t2};
}

template <typename T>
constexpr ambc::detail::LagrangeStencil<T> lagrange_stencil(T u, std::size_t cells) noexcept {
    if (!(u > T(0))) u = T(0);
    if (u > T(cells)) u = T(cells);
    std::size_t c = cell_index(u);
    if (c > cells - 1) c = cells - 1;
    std::size_t first = c > 0 ? c - 1 : 0;
    if (first > cells - 3) first = cells - 3;
    const T a = u - static_cast<T>(first), b = a - T(1), d = a - T(2), e = a - T(3);
    constexpr T sixth = T(1) / T(6), half = T(1) / T(2);
    return {first, {-b * d * e * sixth, a * d * e * half, -a * b * e * half, a * b * d * sixth}};
}

template <typename T, std::size_t Sets>
void accumulate(T* out, const T* entry, T weight) {
    for (std::size_t c = 0; c < Sets; ++c) out[c] += weight * entry[c];
}

template <typename T, std::size_t Sets, std::size_t Angles, std::size_t Magnitudes>
std::array<T, Sets> hermite_polar(const std::array<T, Angles * Magnitudes * 4 * Sets>& table, T step, T f1, T f2) {
    constexpr std::size_t A = Angles, M = Magnitudes, S = Sets;
    const T cells_per_quadrant = T(A / 4);
    T u = diamond_angle(f2, f1) * cells_per_quadrant;
    if (!(u > T(0))) u = T(0);
    std::size_t a = cell_index(u);
    if (a > A - 1) a = A - 1;
    const std::size_t a1 = a + 1 == A ? 0 : a + 1;
    T v = std::sqrt(f1 * f1 + f2 * f2) * (T(1) / step);
    if (!(v > T(0))) v = T(0);
    if (v > T(M - 1)) v = T(M - 1);
    std::size_t m = cell_index(v);
    if (m > M - 2) m = M - 2;
    const auto wr = hermite_weights(v - static_cast<T>(m));
    const auto wt = hermite_weights(u - static_cast<T>(a));
    std::array<T, Sets> out{};
    const auto corner = [&](std::size_t angle, std::size_t magnitude, T r_value, T r_slope, T t_value, T t_slope) {
        const T* node = table.data() + (angle * M + magnitude) * 4 * S;
        accumulate<T, Sets>(out.data(), node, r_value * t_value);
        accumulate<T, Sets>(out.data(), node + S, r_slope * t_value);
        accumulate<T, Sets>(out.data(), node + 2 * S, r_value * t_slope);
        accumulate<T, Sets>(out.data(), node + 3 * S, r_slope * t_slope);
    };
    corner(a, m, wr.value0, wr.slope0, wt.value0, wt.slope0);
    corner(a, m + 1, wr.value1, wr.slope1, wt.value0, wt.slope0);
    corner(a1, m, wr.value0, wr.slope0, wt.value1, wt.slope1);
    corner(a1, m + 1, wr.value1, wr.slope1, wt.value1, wt.slope1);
    return out;
}

// The emitted table without its padding lanes: the layout the previous
// look-up read (made before main, so the timed calls do not test a guard).
template <typename T>
std::array<T, po::angle_count * po::magnitude_count * 4 * r8::current_count> make_unpadded_table() {
    std::array<T, po::angle_count * po::magnitude_count * 4 * r8::current_count> t{};
    for (std::size_t v = 0; v < t.size() / r8::current_count; ++v)
        for (std::size_t c = 0; c < r8::current_count; ++c) t[v * r8::current_count + c] = po::current_table<T>[v * po::current_lanes + c];
    return t;
}
template <typename T>
const auto unpadded_table = make_unpadded_table<T>();

template <typename T>
r8::Currents<T> currents_optimal(const r8::Position<T>& force) {
    const auto f = ambc::sanitized_request(force, T(1e30));
    return previous::hermite_polar<T, r8::current_count, po::angle_count, po::magnitude_count>(
        unpadded_table<T>, po::force_max<T> / static_cast<T>(po::magnitude_count - 1), f[0], f[1]);
}

template <typename T, std::size_t Sets, std::size_t Nodes, std::size_t Magnitudes, std::size_t Segments, std::size_t Buckets>
std::array<T, Sets> capacity_polar(const std::array<T, Nodes * Magnitudes * Sets>& table, const std::array<T, Nodes>& capacity,
                                   const ambc::CapacitySegments<T, Segments, Buckets>& segments, T f1, T f2) {
    constexpr std::size_t N = Nodes, M = Magnitudes, G = Segments, B = Buckets;
    T d = diamond_angle(f2, f1);
    if (d < segments.start[0]) d += T(4);
    const T buckets_per_unit = T(B) / T(4);
    T b = (d - segments.start[0]) * buckets_per_unit;
    if (!(b > T(0))) b = T(0);
    std::size_t bucket = cell_index(b);
    if (bucket > B - 1) bucket = B - 1;
    std::size_t g = segments.bucket[bucket];
    while (g + 1 < G && d >= segments.start[g + 1]) ++g;
    const auto a = previous::lagrange_stencil((d - segments.start[g]) * segments.cells_per_unit[g], segments.cells[g]);
    std::size_t node[4];
    T c = T(0);
    for (std::size_t q = 0; q < 4; ++q) {
        std::size_t n = segments.first_node[g] + a.first + q;
        node[q] = n >= N ? n - N : n;
        c += a.weight[q] * capacity[node[q]];
    }
    T ratio = std::sqrt(f1 * f1 + f2 * f2) / c;  // the stencil as it was: C interpolated, then divided by
    if (!(ratio < T(1))) ratio = T(1);
    const auto m = previous::lagrange_stencil((T(1) - std::sqrt(T(1) - ratio)) * T(Magnitudes - 1), Magnitudes - 1);
    std::array<T, Sets> out{};
    for (std::size_t q = 0; q < 4; ++q)
        for (std::size_t r = 0; r < 4; ++r)
            accumulate<T, Sets>(out.data(), table.data() + (node[q] * M + m.first + r) * Sets, a.weight[q] * m.weight[r]);
    return out;
}

template <typename T>
r8::CoilCurrents<T> flux_limited_coil_currents(const r8::Position<T>& force) {
    namespace fl = po::flux_limited;
    const auto f = ambc::sanitized_request(force, T(1e30));
    return previous::capacity_polar<T, r8::coil_count, fl::node_count, fl::magnitude_count, fl::segment_count, 256>(
        fl::coil_table<T>, fl::capacity_at_node<T>, fl::segments<T>, f[0], f[1]);
}

}  // namespace previous

void BM_CurrentsOptimalPrevious(benchmark::State& state) {
    const auto forces = sample_forces();
    std::size_t k = 0;
    for (auto _ : state) benchmark::DoNotOptimize(previous::currents_optimal(forces[k++ & (sample_count - 1)]));
}
BENCHMARK(BM_CurrentsOptimalPrevious);

void BM_CoilCurrentsOptimalPrevious(benchmark::State& state) {
    const auto forces = sample_forces();
    std::size_t k = 0;
    for (auto _ : state)
        benchmark::DoNotOptimize(r8::coil_currents(previous::currents_optimal(forces[k++ & (sample_count - 1)])));
}
BENCHMARK(BM_CoilCurrentsOptimalPrevious);

void BM_CurrentsFluxLimitedPrevious(benchmark::State& state) {
    auto forces = sample_forces();
    for (auto& f : forces) {
        f[0] *= 1.7;
        f[1] *= 1.7;
    }
    std::size_t k = 0;
    for (auto _ : state)
        benchmark::DoNotOptimize(
            r8::independent_currents(previous::flux_limited_coil_currents(forces[k++ & (sample_count - 1)])));
}
BENCHMARK(BM_CurrentsFluxLimitedPrevious);

// Latency: each force depends on the previous call's currents (times zero),
// so that calls cannot overlap, as in a control loop that makes one call per
// sample; the runs above measure throughput (independent calls overlap).
template <typename LookUp>
void run_dependent(benchmark::State& state, double scale, LookUp&& look_up) {
    auto forces = sample_forces();
    for (auto& f : forces) {
        f[0] *= scale;
        f[1] *= scale;
    }
    std::size_t k = 0;
    double carry = 0;
    for (auto _ : state) {
        auto f = forces[k++ & (sample_count - 1)];
        f[0] += carry;
        carry = look_up(f)[0] * 0.0;
        benchmark::DoNotOptimize(carry);
    }
}

void BM_CurrentsOptimalLatency(benchmark::State& state) {
    run_dependent(state, 1.0, [](const r8::Position<double>& f) { return po::currents_optimal(f); });
}
BENCHMARK(BM_CurrentsOptimalLatency);

void BM_CurrentsOptimalLatencyPrevious(benchmark::State& state) {
    run_dependent(state, 1.0, [](const r8::Position<double>& f) { return previous::currents_optimal(f); });
}
BENCHMARK(BM_CurrentsOptimalLatencyPrevious);

void BM_CurrentsFluxLimitedLatency(benchmark::State& state) {
    run_dependent(state, 1.7, [](const r8::Position<double>& f) { return po::flux_limited::currents(f); });
}
BENCHMARK(BM_CurrentsFluxLimitedLatency);

void BM_CurrentsFluxLimitedLatencyPrevious(benchmark::State& state) {
    run_dependent(state, 1.7, [](const r8::Position<double>& f) {
        return r8::independent_currents(previous::flux_limited_coil_currents(f));
    });
}
BENCHMARK(BM_CurrentsFluxLimitedLatencyPrevious);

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

void BM_CurrentsOptimalFloatPrevious(benchmark::State& state) {
    const auto forces = sample_forces();
    std::array<r8::Position<float>, sample_count> f{};
    for (std::size_t i = 0; i < sample_count; ++i) f[i] = {{static_cast<float>(forces[i][0]), static_cast<float>(forces[i][1])}};
    std::size_t k = 0;
    for (auto _ : state) benchmark::DoNotOptimize(previous::currents_optimal<float>(f[k++ & (sample_count - 1)]));
}
BENCHMARK(BM_CurrentsOptimalFloatPrevious);

// The yardstick of "a look-up that costs what its arithmetic costs":
// currents_optimal's products alone, 16 node vectors of current_lanes times
// their Hermite weights and summed per lane as ambc/interpolation.hpp sums
// them (20 products and 19 sums a lane), at the cells of the same forces,
// with the cells and weights found before the timed loop (none of the index
// arithmetic: diamond angle, square root, clamps, weights). currents_optimal
// over this is the price of finding the cell.
void BM_CurrentsOptimalProductsAlone(benchmark::State& state) {
    constexpr std::size_t A = po::angle_count, M = po::magnitude_count, S = po::current_lanes;
    struct Cell {
        const double* p;
        const double* q;
        std::array<double, 4> angle, magnitude;
    };
    const auto forces = sample_forces();
    std::vector<Cell> cells;
    for (const auto& f : forces) {
        const double u = ambc::detail::diamond_angle(f[1], f[0]) * double(A / 4);
        const std::size_t a = std::min<std::size_t>(static_cast<std::size_t>(u), A - 1), a1 = a + 1 == A ? 0 : a + 1;
        const double v = std::hypot(f[0], f[1]) / (po::force_max<double> / double(M - 1));
        const std::size_t m = std::min<std::size_t>(static_cast<std::size_t>(v), M - 2);
        const auto wt = ambc::detail::hermite_weights(u - double(a)), wr = ambc::detail::hermite_weights(v - double(m));
        cells.push_back({po::current_table<double>.data() + (a * M + m) * 4 * S, po::current_table<double>.data() + (a1 * M + m) * 4 * S,
                         {wt.value0, wt.slope0, wt.value1, wt.slope1}, {wr.value0, wr.slope0, wr.value1, wr.slope1}});
    }
    std::size_t k = 0;
    for (auto _ : state) {
        const Cell& cell = cells[k++ & (sample_count - 1)];
        const double *p = cell.p, *q = cell.q;
        const auto &wt = cell.angle, &wr = cell.magnitude;
        std::array<double, S> out;
        for (std::size_t c = 0; c < S; ++c) {
            const double value0 = (wt[0] * p[c] + wt[1] * p[2 * S + c]) + (wt[2] * q[c] + wt[3] * q[2 * S + c]);
            const double slope0 = (wt[0] * p[S + c] + wt[1] * p[3 * S + c]) + (wt[2] * q[S + c] + wt[3] * q[3 * S + c]);
            const double value1 = (wt[0] * p[4 * S + c] + wt[1] * p[6 * S + c]) + (wt[2] * q[4 * S + c] + wt[3] * q[6 * S + c]);
            const double slope1 = (wt[0] * p[5 * S + c] + wt[1] * p[7 * S + c]) + (wt[2] * q[5 * S + c] + wt[3] * q[7 * S + c]);
            out[c] = (wr[0] * value0 + wr[1] * slope0) + (wr[2] * value1 + wr[3] * slope1);
        }
        benchmark::DoNotOptimize(ambc::detail::copy_first_lanes<double, r8::current_count>(out));
    }
}
BENCHMARK(BM_CurrentsOptimalProductsAlone);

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
        const auto guess = po::coil_currents_optimal(f);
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
void BM_CoilCurrentsOptimalHot(benchmark::State& state) {
    r8::Position<double> f{{123.0, -211.0}};
    for (auto _ : state) {
        benchmark::DoNotOptimize(f);
        benchmark::DoNotOptimize(po::coil_currents_optimal(f));
    }
}
BENCHMARK(BM_CoilCurrentsOptimalHot);

void BM_CurrentsFluxLimitedHot(benchmark::State& state) {
    r8::Position<double> f{{223.0, -411.0}};
    for (auto _ : state) {
        benchmark::DoNotOptimize(f);
        benchmark::DoNotOptimize(po::flux_limited::currents(f));
    }
}
BENCHMARK(BM_CurrentsFluxLimitedHot);
}  // namespace

namespace {
// The compiler's own look-ups, which check every table it emits thousands of
// times: the runtime's kernel at run-time sizes (solve::interpolate_table and
// solve::interpolate_flux_limited now) beside the Eigen copies they replaced
// (below, as they were at 339bb9d). Read the ratio of each pair in one run.
namespace compiler_before {

using Eigen::VectorXd;

double diamond_angle(double y, double x) {
    if (x == 0 && y == 0) return 0;
    if (y >= 0) return x >= 0 ? y / (x + y) : 1 + -x / (-x + y);
    return x < 0 ? 2 + -y / (-x - y) : 3 + x / (x - y);
}

struct Hermite {
    double h00, h10, h01, h11;
    explicit Hermite(double t) {
        const double t2 = t * t, t3 = t2 * t;
        h00 = 2 * t3 - 3 * t2 + 1;
        h10 = t3 - 2 * t2 + t;
        h01 = -2 * t3 + 3 * t2;
        h11 = t3 - t2;
    }
};

VectorXd interpolate_table(const ambc::solve::PowerOptimalTable& t, const VectorXd& force) {
    const Eigen::Index s = t.set_count;
    const auto at = [&](std::size_t node, int d, int per_node) {
        return Eigen::Map<const VectorXd>(
            t.values.data() + (node * static_cast<std::size_t>(per_node) + static_cast<std::size_t>(d)) * static_cast<std::size_t>(s), s);
    };
    const double h = t.force_max / (t.magnitudes - 1);
    double magnitude = std::hypot(force(0), force(1));
    magnitude = std::min(magnitude, t.force_max);
    const double u = diamond_angle(force(1), force(0)) * (t.angles / 4.0);
    const int a = std::min(static_cast<int>(u), t.angles - 1);
    const int a1 = (a + 1) % t.angles;
    const double v = magnitude / h;
    const int m = std::min(static_cast<int>(v), t.magnitudes - 2);
    const Hermite wr(v - m), wt(u - a);
    VectorXd out = VectorXd::Zero(s);
    const auto node = [&](int angle, int mag) { return static_cast<std::size_t>(angle * t.magnitudes + mag); };
    const double hr[2][2] = {{wr.h00, wr.h10}, {wr.h01, wr.h11}};
    const double ht[2][2] = {{wt.h00, wt.h10}, {wt.h01, wt.h11}};
    for (int er = 0; er < 2; ++er)
        for (int et = 0; et < 2; ++et) {
            const std::size_t n = node(et ? a1 : a, m + er);
            out += hr[er][0] * ht[et][0] * at(n, 0, 4) + hr[er][1] * ht[et][0] * at(n, 1, 4) +
                   hr[er][0] * ht[et][1] * at(n, 2, 4) + hr[er][1] * ht[et][1] * at(n, 3, 4);
        }
    return out;
}

std::array<double, 4> lagrange_weights(double x) {
    const double a = x, b = x - 1, c = x - 2, d = x - 3;
    return {-b * c * d / 6, a * c * d / 2, -a * b * d / 2, a * b * c / 6};
}

struct Stencil {
    std::array<int, 4> index{};
    std::array<double, 4> weight{};
};

Stencil row_stencil(double u, int cells) {
    if (!(u > 0)) u = 0;
    if (u > cells) u = cells;
    const int c = std::min(static_cast<int>(u), cells - 1);
    const int first = std::clamp(c - 1, 0, cells - 3);
    Stencil s;
    s.weight = lagrange_weights(u - first);
    for (int q = 0; q < 4; ++q) s.index[static_cast<std::size_t>(q)] = first + q;
    return s;
}

VectorXd interpolate_flux_limited(const ambc::solve::FluxLimitedTable& t, const VectorXd& force) {
    double d = diamond_angle(force(1), force(0));
    if (d < t.segments.front().start) d += 4;
    std::size_t g = 0;
    for (std::size_t s = 1; s < t.segments.size(); ++s)
        if (d >= t.segments[s].start) g = s;
    const auto& seg = t.segments[g];
    Stencil a = row_stencil((d - seg.start) * (seg.cells / (seg.end - seg.start)), seg.cells);
    const int nodes = static_cast<int>(t.capacity.size());
    for (auto& i : a.index) i = (seg.first_node + i) % nodes;
    double c = 0;
    for (std::size_t q = 0; q < 4; ++q) c += a.weight[q] * t.capacity[static_cast<std::size_t>(a.index[q])];
    const double ratio = std::min(force.norm() / c, 1.0);
    const Stencil m = row_stencil((1 - std::sqrt(1 - ratio)) * (t.magnitudes - 1), t.magnitudes - 1);
    VectorXd out = VectorXd::Zero(t.set_count);
    const auto s = static_cast<std::size_t>(t.set_count);
    for (std::size_t q = 0; q < 4; ++q)
        for (std::size_t p = 0; p < 4; ++p) {
            const std::size_t node = static_cast<std::size_t>(a.index[q]) * static_cast<std::size_t>(t.magnitudes) +
                                     static_cast<std::size_t>(m.index[p]);
            out += a.weight[q] * m.weight[p] * Eigen::Map<const VectorXd>(t.values.data() + node * s, t.set_count);
        }
    return out;
}

}  // namespace compiler_before

std::vector<Eigen::VectorXd> compiler_forces(double scale) {
    std::vector<Eigen::VectorXd> out;
    for (const auto& f : sample_forces()) {
        Eigen::VectorXd v(2);
        v << scale * f[0], scale * f[1];
        out.push_back(v);
    }
    return out;
}

// `look_up(force)` over the sample forces scaled by `scale`.
template <typename LookUp>
void run_look_ups(benchmark::State& state, double scale, LookUp&& look_up) {
    const auto forces = compiler_forces(scale);
    std::size_t k = 0;
    for (auto _ : state) benchmark::DoNotOptimize(look_up(forces[k++ & (sample_count - 1)]));
}

void BM_CompilerInterpolateTable_RuntimeKernel(benchmark::State& state) {
    const auto& t = compilation().power_optimal->table;
    run_look_ups(state, 1.0, [&](const Eigen::VectorXd& f) { return ambc::solve::interpolate_table(t, f); });
}
BENCHMARK(BM_CompilerInterpolateTable_RuntimeKernel);

void BM_CompilerInterpolateTable_Before(benchmark::State& state) {
    const auto& t = compilation().power_optimal->table;
    run_look_ups(state, 1.0, [&](const Eigen::VectorXd& f) { return compiler_before::interpolate_table(t, f); });
}
BENCHMARK(BM_CompilerInterpolateTable_Before);

void BM_CompilerInterpolateFluxLimited_RuntimeKernel(benchmark::State& state) {
    const auto& t = *compilation().power_optimal->flux_limited;
    run_look_ups(state, 1.7, [&](const Eigen::VectorXd& f) { return ambc::solve::interpolate_flux_limited(t, f); });
}
BENCHMARK(BM_CompilerInterpolateFluxLimited_RuntimeKernel);

void BM_CompilerInterpolateFluxLimited_Before(benchmark::State& state) {
    const auto& t = *compilation().power_optimal->flux_limited;
    run_look_ups(state, 1.7, [&](const Eigen::VectorXd& f) { return compiler_before::interpolate_flux_limited(t, f); });
}
BENCHMARK(BM_CompilerInterpolateFluxLimited_Before);
}  // namespace
