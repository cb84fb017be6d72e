// The damped minimum-norm Newton iteration of the bias linearization paper's
// Appendix (eq 72-73), once: the compiler's bias solver
// (compiler/solve/bias/bias_linearization.cpp) and a generated bias header's
// solve_linearization() both run this code, so a bank entry is solved by the
// very iteration firmware uses to re-solve it.
//
// Header-only, C++17, no heap, no exceptions; T is the scalar (float or
// double). The caller owns the storage (NewtonStorage below for fixed sizes,
// any buffers of the sizes NewtonWorkspace names for sizes known only at run
// time) and passes the residual r(x) and its Jacobian J(x) as callables:
//   residual(const T* x, T* r)      r: `equations` entries
//   jacobian(const T* x, T* J)      J: equations x unknowns, row-major, every entry written
#pragma once

#if (defined(_MSVC_LANG) ? _MSVC_LANG : __cplusplus) < 201703L
#error "ambc/minimum_norm_newton.hpp needs C++17 or later: compile with -std=c++17 (or a later standard)"
#endif

#include <array>
#include <cstddef>
#include <limits>

namespace ambc {

namespace detail {

// Views into caller-owned storage for one solve of `equations` residuals in
// `unknowns` unknowns (the Jacobian is wide: equations <= unknowns in eq 27,
// though nothing here relies on it).
template <typename T>
struct NewtonWorkspace {
    std::size_t equations = 0, unknowns = 0;
    T* residual = nullptr;        // equations
    T* trial_residual = nullptr;  // equations
    T* trial = nullptr;           // unknowns
    T* step = nullptr;            // unknowns
    T* jacobian = nullptr;        // equations * unknowns, row-major
    T* gram = nullptr;            // equations * equations: JJ', then its factor
    T* multiplier = nullptr;      // equations: y of d = J'y
    std::size_t* order = nullptr;  // equations: pivot order
};

// Values a workspace of these sizes needs, and one laid out in such a buffer
// (with `order` of `equations` entries): for sizes known only at run time.
constexpr std::size_t workspace_values(std::size_t equations, std::size_t unknowns) noexcept {
    return 3 * equations + 2 * unknowns + equations * unknowns + equations * equations;
}

template <typename T>
constexpr NewtonWorkspace<T> workspace_in(T* values, std::size_t* order, std::size_t equations,
                                          std::size_t unknowns) noexcept {
    const std::size_t E = equations, U = unknowns;
    return {E,           U,
            values,      values + E,
            values + 2 * E,  values + 2 * E + U,
            values + 2 * E + 2 * U,  values + 2 * E + 2 * U + E * U,
            values + 2 * E + 2 * U + E * U + E * E,  order};
}

// Fixed-size storage for firmware: everything on the stack of the caller.
template <typename T, std::size_t Equations, std::size_t Unknowns>
struct NewtonStorage {
    std::array<T, Equations> residual{}, trial_residual{}, multiplier{};
    std::array<T, Unknowns> trial{}, step{};
    std::array<T, Equations * Unknowns> jacobian{};
    std::array<T, Equations * Equations> gram{};
    std::array<std::size_t, Equations> order{};
    constexpr NewtonWorkspace<T> workspace() noexcept {
        return {Equations,       Unknowns,    residual.data(),   trial_residual.data(), trial.data(), step.data(),
                jacobian.data(), gram.data(), multiplier.data(), order.data()};
    }
};

template <typename T>
constexpr T absolute(T v) noexcept {
    return v < T(0) ? -v : v;
}

template <typename T>
constexpr T squared_norm(const T* v, std::size_t n) noexcept {
    T sum = T(0);
    for (std::size_t i = 0; i < n; ++i) sum += v[i] * v[i];
    return sum;
}

// max |v_i| <= tolerance; false when any entry (or the tolerance) is NaN.
template <typename T>
constexpr bool within(const T* v, std::size_t n, T tolerance) noexcept {
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) ok = ok && absolute(v[i]) <= tolerance;
    return ok;
}

// Pivots of JJ' below this share of the largest are taken as dependent
// equations (rounding in JJ' is about ε of its largest entry; squaring J's
// condition number leaves nothing of a smaller pivot).
template <typename T>
inline constexpr T dependent_pivot = T(256) * std::numeric_limits<T>::epsilon();

// a'b in four interleaved sums: no single chain of dependent additions, so
// the Gram matrix below costs about what a blocked product would.
template <typename T>
constexpr T dot(const T* a, const T* b, std::size_t n) noexcept {
    T s0 = T(0), s1 = T(0), s2 = T(0), s3 = T(0);
    std::size_t u = 0;
    for (; u + 4 <= n; u += 4) {
        s0 += a[u] * b[u];
        s1 += a[u + 1] * b[u + 1];
        s2 += a[u + 2] * b[u + 2];
        s3 += a[u + 3] * b[u + 3];
    }
    for (; u < n; ++u) s0 += a[u] * b[u];
    return (s0 + s1) + (s2 + s3);
}

template <typename T>
constexpr void swap_entries(T& a, T& b) noexcept {
    const T t = a;
    a = b;
    b = t;
}

// The minimum-norm solution d of J d = b (eq 72), d = J'y with JJ'y = b,
// through an LDL' factor of JJ' with diagonal pivoting (no square root, so
// constexpr). Where the equations are dependent (a pivot below
// dependent_pivot of the largest), y is zero in the dependent ones: d is then
// the minimum-norm solution of the independent equations, which is J's
// least-squares minimum-norm solution whenever b is consistent. Returns false
// when J is zero or not finite (d is then left unchanged).
template <typename T>
constexpr bool minimum_norm_solve(const NewtonWorkspace<T>& w, const T* b, T* d) noexcept {
    const std::size_t E = w.equations, U = w.unknowns;
    const T* J = w.jacobian;
    T* G = w.gram;  // lower triangle G[i * E + k], k <= i, rows and columns in pivot order
    for (std::size_t i = 0; i < E; ++i) {
        for (std::size_t k = 0; k <= i; ++k) G[i * E + k] = dot(J + i * U, J + k * U, U);
        w.order[i] = i;
    }
    // Right-looking LDL' on the lower triangle, pivot = the largest remaining
    // diagonal entry, swapped into place (a symmetric swap of rows and columns).
    T* column = w.multiplier;  // the pivot column, contiguous, during one step
    T largest = T(0);
    std::size_t rank = 0;
    for (; rank < E; ++rank) {
        const std::size_t k = rank;
        std::size_t best = k;
        for (std::size_t i = k + 1; i < E; ++i)
            if (G[i * E + i] > G[best * E + best]) best = i;
        if (best != k) {
            swap_entries(w.order[k], w.order[best]);
            for (std::size_t c = 0; c < k; ++c) swap_entries(G[k * E + c], G[best * E + c]);
            swap_entries(G[k * E + k], G[best * E + best]);
            for (std::size_t i = k + 1; i < best; ++i) swap_entries(G[i * E + k], G[best * E + i]);
            for (std::size_t i = best + 1; i < E; ++i) swap_entries(G[i * E + k], G[i * E + best]);
        }
        const T pivot = G[k * E + k];
        if (k == 0) largest = pivot;
        if (!(pivot > dependent_pivot<T> * largest) || !(pivot < std::numeric_limits<T>::infinity())) break;
        for (std::size_t i = k + 1; i < E; ++i) column[i] = G[i * E + k];
        for (std::size_t i = k + 1; i < E; ++i) {
            T* row = G + i * E;
            const T l = column[i] / pivot;
            for (std::size_t j = k + 1; j <= i; ++j) row[j] -= l * column[j];
            row[k] = l;  // L, below the diagonal
        }
    }
    if (rank == 0) return false;
    // The step is good to about ε·cond(J)² (JJ' squares it): plenty for a
    // Newton step, which the next iteration corrects (cond(J) stays below
    // 1e4 on eq 27's systems near a solution).
    T* z = w.multiplier;  // y in pivot order, zero in the dependent equations
    for (std::size_t i = 0; i < rank; ++i) {  // L z = P b
        T sum = b[w.order[i]];
        for (std::size_t k = 0; k < i; ++k) sum -= G[i * E + k] * z[k];
        z[i] = sum;
    }
    for (std::size_t i = 0; i < rank; ++i) z[i] /= G[i * E + i];  // D
    for (std::size_t i = rank; i-- > 0;) {  // L' z = z
        T sum = z[i];
        for (std::size_t k = i + 1; k < rank; ++k) sum -= G[k * E + i] * z[k];
        z[i] = sum;
    }
    for (std::size_t u = 0; u < U; ++u) d[u] = T(0);
    for (std::size_t i = 0; i < rank; ++i) {
        const T* row = J + w.order[i] * U;
        const T y = z[i];
        for (std::size_t u = 0; u < U; ++u) d[u] += row[u] * y;
    }
    return true;
}

struct NewtonOutcome {
    int iterations = 0;      // steps taken
    bool converged = false;  // max |r| <= tolerance at the end
};

// From x, damped minimum-norm steps (eq 72), each halving Δ of eq 73 up to 30
// times until |r| falls, until max |r_i| <= tolerance, no step lowers |r|, or
// max_iterations steps. x is updated in place; w.residual holds r(x) at the
// end. A NaN in x or the tolerance never converges.
template <typename T, typename Residual, typename Jacobian>
constexpr NewtonOutcome minimum_norm_newton(const NewtonWorkspace<T>& w, T* x, Residual&& residual,
                                            Jacobian&& jacobian, T tolerance, int max_iterations) noexcept {
    const std::size_t E = w.equations, U = w.unknowns;
    NewtonOutcome out;
    residual(static_cast<const T*>(x), w.residual);
    T norm = squared_norm(w.residual, E);
    for (;; ++out.iterations) {
        if (within(w.residual, E, tolerance)) {
            out.converged = true;
            break;
        }
        if (out.iterations >= max_iterations) break;
        jacobian(static_cast<const T*>(x), w.jacobian);
        if (!minimum_norm_solve(w, w.residual, w.step)) break;
        bool improved = false;
        T delta = T(1);  // Δ of eq 73
        for (int halving = 0; halving < 30 && !improved; ++halving, delta *= T(0.5)) {
            for (std::size_t u = 0; u < U; ++u) w.trial[u] = x[u] - delta * w.step[u];
            residual(static_cast<const T*>(w.trial), w.trial_residual);
            const T trial_norm = squared_norm(w.trial_residual, E);
            if (trial_norm < norm) {
                for (std::size_t u = 0; u < U; ++u) x[u] = w.trial[u];
                for (std::size_t i = 0; i < E; ++i) w.residual[i] = w.trial_residual[i];
                norm = trial_norm;
                improved = true;
            }
        }
        if (!improved) break;  // at the floor of rounding, or stuck at a non-solution
    }
    return out;
}

}  // namespace detail

}  // namespace ambc
