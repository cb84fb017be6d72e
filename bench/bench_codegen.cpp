// ambc's generated radial8 arithmetic against its peers, in one binary: a
// hand-written evaluation (hand_radial8.hpp, the baseline) and SymPy's code
// generation in two forms (peers/radial8_sympy.hpp: cse + ccode, integer
// powers expanded; regenerate with bench/peers/radial8_sympy.py): `sympy`
// with the model in the independent currents, `sympy_pole_form` with it in
// the pole currents and I = K i computed first (the 134-flop peer;
// better for the force and the position Jacobian, worse where the chain rule
// through K multiplies out). The peer to beat is the better of the two. Every function is
// called through a pointer the optimiser cannot see through (no inlining into
// the loop, no hoisting), inputs pass DoNotOptimize each iteration. Counters:
// `flops` and `divisions` of one call, counted with flop_count::Counted.
// Before timing, each peer's answer is checked against ambc's (relative 1e-12
// of the largest entry), or the comparison means nothing.
//
//   ./build/bench/bench_codegen --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "flop_count.hpp"
#include "hand_radial8.hpp"
#include "peers/radial8_sympy.hpp"
#include "radial8/radial8.hpp"

namespace {

namespace m8 = ambc::radial8;
using flop_count::Counted;

constexpr std::size_t m = m8::current_count;
using Force = std::array<double, 2>;
using CurrentJacobian = std::array<std::array<double, m>, 2>;
using PositionJacobian = std::array<std::array<double, 2>, 2>;
using Matrices = std::array<std::array<std::array<double, m>, m>, 2>;

// Flat views, so that one checker compares any two answers.
template <typename A>
std::vector<double> flat(const A& a) {
    std::vector<double> out;
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(a[0])>>) {
        out.assign(a.begin(), a.end());
    } else {
        for (const auto& row : a) {
            const auto inner = flat(row);
            out.insert(out.end(), inner.begin(), inner.end());
        }
    }
    return out;
}

// One implementation of the four functions, on any scalar.
template <typename T>
struct Ambc {
    static std::array<T, 2> force(const T* c, const T* q) {
        m8::Currents<T> i;
        std::copy(c, c + m, i.begin());
        return m8::force<T>(i, {q[0], q[1]});
    }
    static std::array<std::array<T, m>, 2> current_jacobian(const T* c, const T* q) {
        m8::Currents<T> i;
        std::copy(c, c + m, i.begin());
        return m8::force_current_jacobian<T>(i, {q[0], q[1]});
    }
    static std::array<std::array<T, 2>, 2> position_jacobian(const T* c, const T* q) {
        m8::Currents<T> i;
        std::copy(c, c + m, i.begin());
        return m8::force_position_jacobian<T>(i, {q[0], q[1]});
    }
    static std::array<std::array<std::array<T, m>, m>, 2> matrices(const T* q) {
        return m8::force_matrices<T>({q[0], q[1]});
    }
};

template <typename T>
struct Hand {
    static std::array<T, 2> force(const T* c, const T* q) { return hand_radial8::force(c, q); }
    static std::array<std::array<T, m>, 2> current_jacobian(const T* c, const T* q) {
        return hand_radial8::force_current_jacobian(c, q);
    }
    static std::array<std::array<T, 2>, 2> position_jacobian(const T* c, const T* q) {
        return hand_radial8::force_position_jacobian(c, q);
    }
    static std::array<std::array<std::array<T, m>, m>, 2> matrices(const T* q) {
        return hand_radial8::force_matrices(q);
    }
};

template <typename T>
struct Sympy {
    static std::array<T, 2> force(const T* c, const T* q) {
        std::array<T, 2> f;
        sympy_radial8::force(c, q, f.data());
        return f;
    }
    static std::array<std::array<T, m>, 2> current_jacobian(const T* c, const T* q) {
        std::array<std::array<T, m>, 2> j;
        sympy_radial8::force_current_jacobian(c, q, reinterpret_cast<T(*)[m]>(j.data()));
        return j;
    }
    static std::array<std::array<T, 2>, 2> position_jacobian(const T* c, const T* q) {
        std::array<std::array<T, 2>, 2> j;
        sympy_radial8::force_position_jacobian(c, q, reinterpret_cast<T(*)[2]>(j.data()));
        return j;
    }
    static std::array<std::array<std::array<T, m>, m>, 2> matrices(const T* q) {
        std::array<std::array<std::array<T, m>, m>, 2> x;
        sympy_radial8::force_matrices(q, reinterpret_cast<T(*)[m][m]>(x.data()));
        return x;
    }
};

// The strongest SymPy peer: the model in the pole currents, I = K i first.
template <typename T>
struct SympyPoleForm {
    static std::array<T, 2> force(const T* c, const T* q) {
        std::array<T, 2> f;
        sympy_radial8_pole_form::force(c, q, f.data());
        return f;
    }
    static std::array<std::array<T, m>, 2> current_jacobian(const T* c, const T* q) {
        std::array<std::array<T, m>, 2> j;
        sympy_radial8_pole_form::force_current_jacobian(c, q, reinterpret_cast<T(*)[m]>(j.data()));
        return j;
    }
    static std::array<std::array<T, 2>, 2> position_jacobian(const T* c, const T* q) {
        std::array<std::array<T, 2>, 2> j;
        sympy_radial8_pole_form::force_position_jacobian(c, q, reinterpret_cast<T(*)[2]>(j.data()));
        return j;
    }
    static std::array<std::array<std::array<T, m>, m>, 2> matrices(const T* q) {
        std::array<std::array<std::array<T, m>, m>, 2> x;
        sympy_radial8_pole_form::force_matrices(q, reinterpret_cast<T(*)[m][m]>(x.data()));
        return x;
    }
};

// The operating point: currents of a few amperes, the rotor off centre.
const double currents[m] = {1.3, -0.7, 2.1, 0.4, -1.6, 0.9, 1.1};
const double position[2] = {1.2e-4, -2.3e-4};
const Counted counted_currents[m] = {1.3, -0.7, 2.1, 0.4, -1.6, 0.9, 1.1};
const Counted counted_position[2] = {1.2e-4, -2.3e-4};

enum class Function { force, current_jacobian, position_jacobian, matrices };

template <template <typename> class Impl>
std::vector<double> evaluate(Function f) {
    switch (f) {
        case Function::force: return flat(Impl<double>::force(currents, position));
        case Function::current_jacobian: return flat(Impl<double>::current_jacobian(currents, position));
        case Function::position_jacobian: return flat(Impl<double>::position_jacobian(currents, position));
        case Function::matrices: return flat(Impl<double>::matrices(position));
    }
    return {};
}

template <template <typename> class Impl>
flop_count::Counters count(Function f) {
    const Counted* c = counted_currents;
    const Counted* q = counted_position;
    return flop_count::count([&] {
        switch (f) {
            case Function::force: benchmark::DoNotOptimize(Impl<Counted>::force(c, q)); break;
            case Function::current_jacobian: benchmark::DoNotOptimize(Impl<Counted>::current_jacobian(c, q)); break;
            case Function::position_jacobian: benchmark::DoNotOptimize(Impl<Counted>::position_jacobian(c, q)); break;
            case Function::matrices: benchmark::DoNotOptimize(Impl<Counted>::matrices(q)); break;
        }
    });
}

template <template <typename> class Impl>
bool agrees_with_ambc(Function f) {
    const auto mine = evaluate<Impl>(f);
    const auto reference = evaluate<Ambc>(f);
    double scale = 0.0;
    for (double v : reference) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < mine.size(); ++i)
        if (!(std::abs(mine[i] - reference[i]) <= 1e-12 * scale)) return false;
    return mine.size() == reference.size();
}

template <template <typename> class Impl>
void run(benchmark::State& state, Function f) {
    if (!agrees_with_ambc<Impl>(f)) {
        state.SkipWithError("disagrees with ambc's generated function");
        return;
    }
    const auto counted = count<Impl>(f);
    // Through volatile pointers: the optimiser sees an opaque call, as firmware calling a header it cannot inline would.
    auto* volatile force = &Impl<double>::force;
    auto* volatile current_jacobian = &Impl<double>::current_jacobian;
    auto* volatile position_jacobian = &Impl<double>::position_jacobian;
    auto* volatile matrices = &Impl<double>::matrices;
    double c[m], q[2];
    std::copy(currents, currents + m, c);
    std::copy(position, position + 2, q);
    for (auto _ : state) {
        benchmark::DoNotOptimize(c);
        benchmark::DoNotOptimize(q);
        switch (f) {
            case Function::force: benchmark::DoNotOptimize(force(c, q)); break;
            case Function::current_jacobian: benchmark::DoNotOptimize(current_jacobian(c, q)); break;
            case Function::position_jacobian: benchmark::DoNotOptimize(position_jacobian(c, q)); break;
            case Function::matrices: benchmark::DoNotOptimize(matrices(q)); break;
        }
        benchmark::ClobberMemory();
    }
    state.counters["flops"] = static_cast<double>(counted.operations);
    state.counters["divisions"] = static_cast<double>(counted.divisions);
    state.counters["calls"] = static_cast<double>(counted.calls);
}

void hand(benchmark::State& state, Function f) { run<Hand>(state, f); }
void sympy(benchmark::State& state, Function f) { run<Sympy>(state, f); }
void sympy_pole_form(benchmark::State& state, Function f) { run<SympyPoleForm>(state, f); }
void ambc(benchmark::State& state, Function f) { run<Ambc>(state, f); }

#define AMBC_PEERS(function)                                    \
    BENCHMARK_CAPTURE(hand, function, Function::function);     \
    BENCHMARK_CAPTURE(sympy, function, Function::function);    \
    BENCHMARK_CAPTURE(sympy_pole_form, function, Function::function); \
    BENCHMARK_CAPTURE(ambc, function, Function::function)

AMBC_PEERS(force);
AMBC_PEERS(current_jacobian);
AMBC_PEERS(position_jacobian);
AMBC_PEERS(matrices);

}  // namespace

namespace {

// force_and_jacobians(): force and both Jacobians, which a controller's
// linearization or a Newton step wants together, from one body with the
// gaps, reciprocals and node potentials computed once; against the three
// separate calls (baseline) in the same run. Both opaque, both checked equal.
template <typename T>
struct Three {
    std::array<T, 2> force;
    std::array<std::array<T, m>, 2> current_jacobian;
    std::array<std::array<T, 2>, 2> position_jacobian;
};

template <typename T>
Three<T> three_calls(const T* c, const T* q) {
    return {Ambc<T>::force(c, q), Ambc<T>::current_jacobian(c, q), Ambc<T>::position_jacobian(c, q)};
}

template <typename T>
Three<T> one_call(const T* c, const T* q) {
    m8::Currents<T> i;
    std::copy(c, c + m, i.begin());
    const auto r = m8::force_and_jacobians<T>(i, {q[0], q[1]});
    return {r.force, r.current_jacobian, r.position_jacobian};
}

std::vector<double> flat_three(const Three<double>& t) {
    auto out = flat(t.force);
    for (const auto& part : {flat(t.current_jacobian), flat(t.position_jacobian)}) out.insert(out.end(), part.begin(), part.end());
    return out;
}

template <Three<double> (*Call)(const double*, const double*), Three<Counted> (*Counting)(const Counted*, const Counted*)>
void together(benchmark::State& state) {
    const auto mine = flat_three(Call(currents, position)), reference = flat_three(three_calls<double>(currents, position));
    double scale = 0.0;
    for (double v : reference) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < mine.size(); ++k)
        if (!(std::abs(mine[k] - reference[k]) <= 1e-12 * scale)) {
            state.SkipWithError("force_and_jacobians() disagrees with the three calls");
            return;
        }
    const auto counted = flop_count::count([&] { benchmark::DoNotOptimize(Counting(counted_currents, counted_position)); });
    auto* volatile call = Call;
    double c[m], q[2];
    std::copy(currents, currents + m, c);
    std::copy(position, position + 2, q);
    for (auto _ : state) {
        benchmark::DoNotOptimize(c);
        benchmark::DoNotOptimize(q);
        benchmark::DoNotOptimize(call(c, q));
        benchmark::ClobberMemory();
    }
    state.counters["flops"] = static_cast<double>(counted.operations);
    state.counters["divisions"] = static_cast<double>(counted.divisions);
}

BENCHMARK_TEMPLATE(together, three_calls<double>, three_calls<Counted>)->Name("ambc/force_and_both_jacobians_by_three_calls");
BENCHMARK_TEMPLATE(together, one_call<double>, one_call<Counted>)->Name("ambc/force_and_jacobians");

}  // namespace
