// Cubic Hermite look-up tables: what an emitted power-optimal inverse reads.
// Header-only, C++17, no heap, no exceptions; T is the scalar (float or double).
//
// Layouts (the compiler writes them; solve/power_optimal_inverse.hpp):
//  line:  node m at x_m = x_min + m·h holds  v, h·dv/dx            (2 vectors)
//  polar: node (a, m) at diamond angle D_a = 4a/A, s_m = m·h holds
//         v, h·∂v/∂s, ΔD·∂v/∂D, h·ΔD·∂²v/∂s∂D                      (4 vectors)
//  flux-limited (capacity_polar, capacity_line): values only, cubic
//         Lagrange; see solve/flux_limited_table.hpp.
// Derivatives are stored pre-scaled to one cell, so the interpolant is a
// sum of table entries times Hermite weights and nothing else.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ambc {

namespace detail {

template <typename T>
struct HermiteWeights {
    T value0, slope0, value1, slope1;
};

template <typename T>
constexpr HermiteWeights<T> hermite_weights(T t) noexcept {
    const T t2 = t * t;
    const T t3 = t2 * t;
    return {T(2) * t3 - T(3) * t2 + T(1), t3 - T(2) * t2 + t, T(3) * t2 - T(2) * t3, t3 - t2};
}

// The diamond angle of (x, y): quadrant number plus the far axis's share of
// |x| + |y|, in [0, 4); continuous and monotone in the angle, one division.
// Written with selects, not nested branches, so that the time of a call does
// not depend on the quadrant of the force (a control loop's worst case is
// its budget).
template <typename T>
constexpr T diamond_angle(T y, T x) noexcept {
    const bool x_negative = x < T(0), y_negative = y < T(0);
    const T ax = x_negative ? -x : x, ay = y_negative ? -y : y;
    const T sum = ax + ay;
    // Quadrants 0 and 2 measure from the x axis (share of |y|), 1 and 3 from the y axis.
    const bool odd = x_negative != y_negative;
    const T far = odd ? ax : ay;
    const T quadrant = T(y_negative ? 2 : 0) + T(odd ? 1 : 0);
    return quadrant + (sum > T(0) ? far / sum : T(0));
}

// floor(v) for 0 <= v < 2^31 as an index: the conversion through int is one
// instruction, where one straight to std::size_t is a branchy sequence on x86-64.
template <typename T>
constexpr std::size_t cell_index(T v) noexcept {
    return static_cast<std::size_t>(static_cast<int>(v));
}

template <typename T, std::size_t N>
constexpr void accumulate(std::array<T, N>& out, const T* entry, T weight) noexcept {
    for (std::size_t c = 0; c < N; ++c) out[c] += weight * entry[c];
}

}  // namespace detail

// x outside [x_min, x_min + (Nodes−1)·h] is clamped to the nearest end.
template <typename T, std::size_t Sets, std::size_t Nodes>
constexpr std::array<T, Sets> hermite_line(const std::array<T, Nodes * 2 * Sets>& table, T x_min, T step, T x) noexcept {
    static_assert(Nodes >= 2, "a line table needs two nodes");
    T v = (x - x_min) * (T(1) / step);
    if (!(v > T(0))) v = T(0);  // also catches NaN
    if (v > T(Nodes - 1)) v = T(Nodes - 1);
    std::size_t m = detail::cell_index(v);
    if (m > Nodes - 2) m = Nodes - 2;
    const auto w = detail::hermite_weights(v - static_cast<T>(m));
    std::array<T, Sets> out{};
    const T* node = table.data() + m * 2 * Sets;
    detail::accumulate(out, node, w.value0);
    detail::accumulate(out, node + Sets, w.slope0);
    detail::accumulate(out, node + 2 * Sets, w.value1);
    detail::accumulate(out, node + 3 * Sets, w.slope1);
    return out;
}

// (f1, f2) in polar form: magnitude clamped to s_max = (Magnitudes−1)·h,
// direction kept. Bicubic Hermite in (s, D), periodic in D.
// The angle's division and the magnitude's square root do not depend on each
// other, and 1/step is a constant of the table (a multiply, not a second
// division after the square root).
template <typename T, std::size_t Sets, std::size_t Angles, std::size_t Magnitudes>
inline std::array<T, Sets> hermite_polar(const std::array<T, Angles * Magnitudes * 4 * Sets>& table, T step, T f1,
                                         T f2) noexcept {
    static_assert(Angles >= 2 && Magnitudes >= 2, "a polar table needs two angles and two magnitudes");
    static_assert(Angles % 4 == 0, "a polar table's cells never span two quadrants");
    constexpr T cells_per_quadrant = T(Angles / 4);
    T u = detail::diamond_angle(f2, f1) * cells_per_quadrant;
    if (!(u > T(0))) u = T(0);
    std::size_t a = detail::cell_index(u);
    if (a > Angles - 1) a = Angles - 1;
    const std::size_t a1 = a + 1 == Angles ? 0 : a + 1;

    T v = std::sqrt(f1 * f1 + f2 * f2) * (T(1) / step);
    if (!(v > T(0))) v = T(0);
    if (v > T(Magnitudes - 1)) v = T(Magnitudes - 1);
    std::size_t m = detail::cell_index(v);
    if (m > Magnitudes - 2) m = Magnitudes - 2;

    const auto wr = detail::hermite_weights(v - static_cast<T>(m));
    const auto wt = detail::hermite_weights(u - static_cast<T>(a));
    std::array<T, Sets> out{};
    const auto corner = [&](std::size_t angle, std::size_t magnitude, T r_value, T r_slope, T t_value, T t_slope) {
        const T* node = table.data() + (angle * Magnitudes + magnitude) * 4 * Sets;
        detail::accumulate(out, node, r_value * t_value);
        detail::accumulate(out, node + Sets, r_slope * t_value);
        detail::accumulate(out, node + 2 * Sets, r_value * t_slope);
        detail::accumulate(out, node + 3 * Sets, r_slope * t_slope);
    };
    corner(a, m, wr.value0, wr.slope0, wt.value0, wt.slope0);
    corner(a, m + 1, wr.value1, wr.slope1, wt.value0, wt.slope0);
    corner(a1, m, wr.value0, wr.slope0, wt.value1, wt.slope1);
    corner(a1, m + 1, wr.value1, wr.slope1, wt.value1, wt.slope1);
    return out;
}

namespace detail {

// Cubic Lagrange interpolation over four of a row's cells + 1 nodes, the
// stencil kept inside the row (one-sided at its ends): the layout of the
// flux-limited tables, which store values only (their rows end in a fold,
// where the derivative along the row is singular).
template <typename T>
struct LagrangeStencil {
    std::size_t first;
    T weight[4];
};

template <typename T>
constexpr LagrangeStencil<T> lagrange_stencil(T u, std::size_t cells) noexcept {
    if (!(u > T(0))) u = T(0);  // also catches NaN
    if (u > T(cells)) u = T(cells);
    std::size_t c = cell_index(u);
    if (c > cells - 1) c = cells - 1;
    std::size_t first = c > 0 ? c - 1 : 0;
    if (first > cells - 3) first = cells - 3;
    const T a = u - static_cast<T>(first), b = a - T(1), d = a - T(2), e = a - T(3);
    constexpr T sixth = T(1) / T(6), half = T(1) / T(2);
    return {first, {-b * d * e * sixth, a * d * e * half, -a * b * e * half, a * b * d * sixth}};
}

// The magnitude stencil of a flux-limited row: t of |f| = C·ρ(t),
// ρ(t) = 1 − (1 − t)², the magnitude clamped to the capacity.
template <typename T, std::size_t Magnitudes>
inline LagrangeStencil<T> capacity_stencil(T magnitude, T capacity) noexcept {
    T ratio = magnitude / capacity;
    if (!(ratio < T(1))) ratio = T(1);
    return lagrange_stencil((T(1) - std::sqrt(T(1) - ratio)) * T(Magnitudes - 1), Magnitudes - 1);
}

}  // namespace detail

// Segments of a flux-limited polar table in diamond angle: segment g starts
// at start[g] (a corner of the capacity C(θ) or a quadrant boundary), has
// cells[g] cells of 1/cells_per_unit[g] each, and its nodes are
// first_node[g] .. first_node[g] + cells[g] (the last one is the next
// segment's first; indices wrap around the circle).
// bucket[b] is the segment holding D = start[0] + b·4/Buckets, so that
// finding the segment costs a multiply and rarely a step, not a search.
template <typename T, std::size_t Segments, std::size_t Buckets = 256>
struct CapacitySegments {
    std::array<T, Segments> start;
    std::array<T, Segments> cells_per_unit;
    std::array<std::size_t, Segments> first_node;
    std::array<std::size_t, Segments> cells;
    std::array<std::uint16_t, Buckets> bucket;
};

// Flux-limited look-up, two dofs: node (a, m) holds the currents at
// |f| = capacity[a]·ρ(m/(Magnitudes − 1)) towards angle node a (ρ above). The capacity
// of the force's direction is interpolated with the same angle weights (and
// written to *capacity_out when asked); a larger magnitude is clamped to it,
// direction kept.
template <typename T, std::size_t Sets, std::size_t Nodes, std::size_t Magnitudes, std::size_t Segments, std::size_t Buckets>
inline std::array<T, Sets> capacity_polar(const std::array<T, Nodes * Magnitudes * Sets>& table,
                                          const std::array<T, Nodes>& capacity,
                                          const CapacitySegments<T, Segments, Buckets>& segments, T f1, T f2,
                                          T* capacity_out = nullptr) noexcept {
    static_assert(Magnitudes >= 4 && Segments >= 1 && Segments < 65536 && Buckets >= 1,
                  "a flux-limited table needs 4 magnitudes and a segment");
    T d = detail::diamond_angle(f2, f1);
    if (d < segments.start[0]) d += T(4);
    constexpr T buckets_per_unit = T(Buckets) / T(4);
    T b = (d - segments.start[0]) * buckets_per_unit;
    if (!(b > T(0))) b = T(0);
    std::size_t bucket = detail::cell_index(b);
    if (bucket > Buckets - 1) bucket = Buckets - 1;
    std::size_t g = segments.bucket[bucket];
    while (g + 1 < Segments && d >= segments.start[g + 1]) ++g;
    const auto a = detail::lagrange_stencil((d - segments.start[g]) * segments.cells_per_unit[g], segments.cells[g]);
    std::size_t node[4];
    T c = T(0);
    for (std::size_t q = 0; q < 4; ++q) {
        std::size_t n = segments.first_node[g] + a.first + q;
        node[q] = n >= Nodes ? n - Nodes : n;
        c += a.weight[q] * capacity[node[q]];
    }
    if (capacity_out) *capacity_out = c;
    const auto m = detail::capacity_stencil<T, Magnitudes>(std::sqrt(f1 * f1 + f2 * f2), c);
    std::array<T, Sets> out{};
    for (std::size_t q = 0; q < 4; ++q)
        for (std::size_t r = 0; r < 4; ++r)
            detail::accumulate(out, table.data() + (node[q] * Magnitudes + m.first + r) * Sets, a.weight[q] * m.weight[r]);
    return out;
}

// Flux-limited look-up, one dof: node 0 is the ray f > 0, node 1 the ray
// f < 0, each as a row of the polar layout.
template <typename T, std::size_t Sets, std::size_t Magnitudes>
inline std::array<T, Sets> capacity_line(const std::array<T, 2 * Magnitudes * Sets>& table,
                                         const std::array<T, 2>& capacity, T f, T* capacity_out = nullptr) noexcept {
    static_assert(Magnitudes >= 4, "a flux-limited table needs 4 magnitudes");
    const std::size_t node = f < T(0) ? 1 : 0;
    const T c = capacity[node];
    if (capacity_out) *capacity_out = c;
    const auto m = detail::capacity_stencil<T, Magnitudes>(f < T(0) ? -f : f, c);
    std::array<T, Sets> out{};
    for (std::size_t r = 0; r < 4; ++r)
        detail::accumulate(out, table.data() + (node * Magnitudes + m.first + r) * Sets, m.weight[r]);
    return out;
}

// y = Σ_c x[c]·columns[c]: a matrix product from the matrix's columns, each
// output summed in its own lane (no reduction chain per row, so it
// vectorises across outputs).
template <typename T, std::size_t Rows, std::size_t Cols>
constexpr std::array<T, Rows> combine_columns(const std::array<std::array<T, Rows>, Cols>& columns,
                                              const std::array<T, Cols>& x) noexcept {
    std::array<T, Rows> y{};
    for (std::size_t c = 0; c < Cols; ++c)
        for (std::size_t r = 0; r < Rows; ++r) y[r] += columns[c][r] * x[c];
    return y;
}

}  // namespace ambc
