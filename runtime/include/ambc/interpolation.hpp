// Cubic Hermite look-up tables: what an emitted power-optimal inverse reads.
// Header-only, C++17, no heap, no exceptions; T is the scalar (float or double).
//
// Layouts (the compiler writes them; solve/power_optimal/power_optimal_inverse.hpp):
//  line:  node m at x_m = x_min + m·h holds  v, h·dv/dx            (2 vectors)
//  polar: node (a, m) at diamond angle D_a = 4a/A, s_m = m·h holds
//         v, h·∂v/∂s, ΔD·∂v/∂D, h·ΔD·∂²v/∂s∂D                      (4 vectors)
//  flux-limited (capacity_polar, capacity_line): values only, cubic
//         Lagrange; see solve/power_optimal/flux_limited_table.hpp.
// Derivatives are stored pre-scaled to one cell, so the interpolant is a
// sum of table entries times Hermite weights and nothing else.
// Each vector of Sets entries is stored in Lanes >= Sets slots, the rest 0
// (padded_lane_count: the emitted tables use it), so that a look-up is whole
// SIMD vectors with no scalar tail: with 7 currents, 8 lanes are 4 SSE2,
// 2 AVX2 or 1 AVX-512 operation per product, where 7 took 3 SSE2 and a
// scalar one, or 1 AVX2, 1 SSE2 and a scalar one.
//
// These kernels exist once: the compiler builds and checks its tables with
// them (solve/power_optimal/power_optimal_inverse.cpp, solve/power_optimal/flux_limited_table.cpp), so a
// table is checked by the code that reads it in firmware. Each look-up is a
// kernel in namespace detail whose sizes are either std::size_t (the
// compiler's, known at run time) or Fixed<N> (the public functions below:
// compile-time sizes, so the loops unroll as if written for them).
#pragma once

#if (defined(_MSVC_LANG) ? _MSVC_LANG : __cplusplus) < 201703L
#error "ambc/interpolation.hpp needs C++17 or later: compile with -std=c++17 (or a later standard)"
#endif

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

// A kernel's output never aliases its table: said so, Clang vectorises the
// look-ups' loops over the currents, which it kept scalar without it
// (radial8_power's currents_optimal at -O3, x86-64 baseline: 41.8 → 31.6 ns;
// GCC, which checks the overlap at run time instead, 28.2).
// GCC, Clang and MSVC spell it __restrict.
#if defined(__GNUC__) || defined(__clang__) || defined(_MSC_VER)
#define AMBC_RESTRICT __restrict
#else
#define AMBC_RESTRICT
#endif

namespace ambc {

// The slots a table vector of `sets` entries takes: rounded up to even, so
// that no x86 vector width leaves a scalar remainder (an odd remainder is
// a scalar operation per product; an even one a 2-lane one) and at most one
// slot a vector is spent on it.
constexpr std::size_t padded_lane_count(std::size_t sets) noexcept { return sets + (sets & 1); }

namespace detail {

template <std::size_t N>
using Fixed = std::integral_constant<std::size_t, N>;

template <typename T>
struct HermiteWeights {
    T value0, slope0, value1, slope1;
};

// Factored, each weight is two dependent operations after t², where the
// power form (2t³ − 3t² + 1, …) was five: the weights are on the look-up's
// critical path (fraction, weights, products), and with 8 currents in one
// AVX-512 vector that path is the look-up's time (radial8_power's
// currents_optimal at -march=native: 20.4 → 17.7 ns with copy_first_lanes
// below; at the x86-64 baseline 27.8 → 27.7, no change).
template <typename T>
constexpr HermiteWeights<T> hermite_weights(T t) noexcept {
    const T t2 = t * t, rest = T(1) - t;
    const T value1 = t2 * (T(3) - T(2) * t);
    return {T(1) - value1, t * (rest * rest), value1, t2 * (t - T(1))};
}

// The diamond angle of (x, y): quadrant number plus the far axis's share of
// |x| + |y|, in [0, 4); continuous and monotone in the angle, one division.
// Written with selects, not nested branches, so that the time of a call does
// not depend on the quadrant of the force (a control loop's worst case is
// its budget). A polar look-up scales it by its cells per quadrant after the
// division, not the numerator before it: the numerator of a force near the
// largest double would overflow.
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

// Where the target is known to round to a whole number in one instruction
// (x86 with SSE4.1 or AVX, AArch64), a look-up finds its stencil's first
// node as trunc(v), clamped in floating point, and v's offset from it while
// the index converts beside it (stencil_start below): about 3 ns of
// radial8_power's 18 ns currents_optimal at -march=native. Elsewhere std::trunc may be a library call (x86-64 at its SSE2 baseline, a
// Cortex-M without VRINT), and the fraction waits for the conversion to int
// and back instead. Both give the same numbers
// (tests/firmware/rounding_path_test.cpp).
#if ((defined(__x86_64__) || defined(__i386__) || defined(_M_X64) || defined(_M_IX86)) && \
     (defined(__SSE4_1__) || defined(__AVX__))) ||                                       \
    defined(__aarch64__) || defined(_M_ARM64)
inline constexpr bool rounds_in_one_instruction = true;
#else
inline constexpr bool rounds_in_one_instruction = false;
#endif

// The first node of an interpolation stencil that starts `back` nodes
// before v's cell: ⌊v⌋ − back, clamped to [0, last], and v's offset from it
// (the fraction in the cell for a Hermite cubic, back 0; 0 to 3 for a cubic
// Lagrange stencil, back 1). v >= 0 (clamped by the caller). Every look-up
// finds its cells here, so the choice of path above is made once.
template <typename T>
struct StencilStart {
    std::size_t index;
    T offset;
};

template <typename T>
inline StencilStart<T> stencil_start(T v, std::size_t back, std::size_t last) noexcept {
    if constexpr (rounds_in_one_instruction) {
        T node = std::trunc(v) - static_cast<T>(back);
        if (!(node > T(0))) node = T(0);
        if (node > static_cast<T>(last)) node = static_cast<T>(last);
        return {cell_index(node), v - node};
    } else {
        std::size_t c = cell_index(v);
        c = c > back ? c - back : 0;
        if (c > last) c = last;
        return {c, v - static_cast<T>(c)};
    }
}

// The line layout's look-up into out[0 .. lanes) (the table's vector
// stride, >= the set count: the padding lanes come out 0); nodes >= 2.
template <typename T, typename Lanes, typename Nodes>
inline void hermite_line(const T* AMBC_RESTRICT table, Lanes lanes, Nodes nodes, T x_min, T step, T x,
                         T* AMBC_RESTRICT out) noexcept {
    const std::size_t last = static_cast<std::size_t>(nodes) - 1;
    T v = (x - x_min) * (T(1) / step);
    if (!(v > T(0))) v = T(0);  // also catches NaN
    if (v > T(last)) v = T(last);
    const auto cell = detail::stencil_start(v, 0, last - 1);
    const auto w = detail::hermite_weights(cell.offset);
    const std::size_t S = static_cast<std::size_t>(lanes);
    const T* node = table + cell.index * 2 * S;
    for (std::size_t c = 0; c < S; ++c)
        out[c] = (w.value0 * node[c] + w.slope0 * node[S + c]) + (w.value1 * node[2 * S + c] + w.slope1 * node[3 * S + c]);
}

// The polar layout's look-up into out[0 .. lanes) (the vector stride, as
// for the line); angles a multiple of 4, magnitudes >= 2.
template <typename T, typename Lanes, typename Angles, typename Magnitudes>
inline void hermite_polar(const T* AMBC_RESTRICT table, Lanes lanes, Angles angles, Magnitudes magnitudes, T step, T f1,
                          T f2, T* AMBC_RESTRICT out) noexcept {
    const std::size_t A = static_cast<std::size_t>(angles), M = static_cast<std::size_t>(magnitudes);
    const std::size_t S = static_cast<std::size_t>(lanes);
    const T cells_per_quadrant = T(A / 4);
    T u = detail::diamond_angle(f2, f1) * cells_per_quadrant;
    if (!(u > T(0))) u = T(0);
    const auto angle = detail::stencil_start(u, 0, A - 1);
    const std::size_t a = angle.index, a1 = a + 1 == A ? 0 : a + 1;

    T v = std::sqrt(f1 * f1 + f2 * f2) * (T(1) / step);
    if (!(v > T(0))) v = T(0);
    if (v > T(M - 1)) v = T(M - 1);
    const auto magnitude = detail::stencil_start(v, 0, M - 2);
    const std::size_t m = magnitude.index;

    const auto wr = detail::hermite_weights(magnitude.offset);
    const auto wt = detail::hermite_weights(angle.offset);
    // The bicubic as two cubics: along the angle at both magnitude nodes (the
    // value and its d/ds), then along the magnitude. Each output is its own
    // short sum (no chain of 16 additions through out[]), the angle nodes'
    // two blocks of 8 vectors (nodes m and m + 1 are adjacent) are read
    // straight through, and 8 weights stay in registers where 16 products
    // of them would not.
    const T* p = table + (a * M + m) * 4 * S;   // angle node a: v, ds, dD, cross at m, then at m + 1
    const T* q = table + (a1 * M + m) * 4 * S;  // angle node a + 1
    for (std::size_t c = 0; c < S; ++c) {
        const T value0 = (wt.value0 * p[c] + wt.slope0 * p[2 * S + c]) + (wt.value1 * q[c] + wt.slope1 * q[2 * S + c]);
        const T slope0 = (wt.value0 * p[S + c] + wt.slope0 * p[3 * S + c]) + (wt.value1 * q[S + c] + wt.slope1 * q[3 * S + c]);
        const T value1 =
            (wt.value0 * p[4 * S + c] + wt.slope0 * p[6 * S + c]) + (wt.value1 * q[4 * S + c] + wt.slope1 * q[6 * S + c]);
        const T slope1 =
            (wt.value0 * p[5 * S + c] + wt.slope0 * p[7 * S + c]) + (wt.value1 * q[5 * S + c] + wt.slope1 * q[7 * S + c]);
        out[c] = (wr.value0 * value0 + wr.slope0 * slope0) + (wr.value1 * value1 + wr.slope1 * slope1);
    }
}

}  // namespace detail

namespace detail {

// The table's Sets entries of a look-up's Lanes. By memcpy: GCC copied a
// loop's 7 of 8 lanes by a 32-byte load at byte 24 of the 64-byte vector
// just stored, which the store cannot forward (a stall on every call,
// ~1 ns of radial8_power's 7-current look-ups at -march=native); memcpy's
// bytes it copies in loads that start where the store's halves do.
template <typename T, std::size_t Sets, std::size_t Lanes>
inline std::array<T, Sets> copy_first_lanes(const std::array<T, Lanes>& all) noexcept {
    static_assert(std::is_trivially_copyable_v<T> && Sets <= Lanes, "lanes are plain scalars");
    std::array<T, Sets> out;
    std::memcpy(out.data(), all.data(), Sets * sizeof(T));
    return out;
}

}  // namespace detail

// x outside [x_min, x_min + (Nodes−1)·h] is clamped to the nearest end.
// Lanes: the table's vector stride (padded_lane_count(Sets) in emitted code).
template <typename T, std::size_t Sets, std::size_t Nodes, std::size_t Lanes = Sets>
inline std::array<T, Sets> hermite_line(const std::array<T, Nodes * 2 * Lanes>& table, T x_min, T step, T x) noexcept {
    static_assert(Nodes >= 2, "a line table needs two nodes");
    static_assert(Lanes >= Sets, "a table vector holds every set");
    std::array<T, Lanes> out{};
    detail::hermite_line(table.data(), detail::Fixed<Lanes>{}, detail::Fixed<Nodes>{}, x_min, step, x, out.data());
    return detail::copy_first_lanes<T, Sets>(out);
}

// (f1, f2) in polar form: magnitude clamped to s_max = (Magnitudes−1)·h,
// direction kept. Bicubic Hermite in (s, D), periodic in D.
// The angle's division and the magnitude's square root do not depend on each
// other, and 1/step is a constant of the table (a multiply, not a second
// division after the square root).
template <typename T, std::size_t Sets, std::size_t Angles, std::size_t Magnitudes, std::size_t Lanes = Sets>
inline std::array<T, Sets> hermite_polar(const std::array<T, Angles * Magnitudes * 4 * Lanes>& table, T step, T f1,
                                         T f2) noexcept {
    static_assert(Angles >= 2 && Magnitudes >= 2, "a polar table needs two angles and two magnitudes");
    static_assert(Angles % 4 == 0, "a polar table's cells never span two quadrants");
    static_assert(Lanes >= Sets, "a table vector holds every set");
    std::array<T, Lanes> out{};
    detail::hermite_polar(table.data(), detail::Fixed<Lanes>{}, detail::Fixed<Angles>{}, detail::Fixed<Magnitudes>{},
                          step, f1, f2, out.data());
    return detail::copy_first_lanes<T, Sets>(out);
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
inline LagrangeStencil<T> lagrange_stencil(T u, std::size_t cells) noexcept {
    if (!(u > T(0))) u = T(0);  // also catches NaN
    if (u > T(cells)) u = T(cells);
    const auto start = stencil_start(u, 1, cells - 3);
    const std::size_t first = start.index;
    const T a = start.offset, b = a - T(1), d = a - T(2), e = a - T(3);
    constexpr T sixth = T(1) / T(6), half = T(1) / T(2);
    // Two dependent products per weight, not three: the weights are on the
    // flux-limited look-up's critical path twice (angle, then magnitude).
    const T ab = a * b, de = d * e;
    return {first, {(b * -sixth) * de, (a * half) * de, ab * (e * -half), ab * (d * sixth)}};
}

// The magnitude stencil of a flux-limited row: t of |f| = C·ρ(t),
// ρ(t) = 1 − (1 − t)², the magnitude clamped to the capacity. It takes 1/C:
// the look-up's chain from the force's angle to its currents already holds
// a division (the diamond angle) and a square root, and a second division
// there costs more than the rest of the index arithmetic.
template <typename T, typename Magnitudes>
inline LagrangeStencil<T> capacity_stencil(T magnitude, T inverse_capacity, Magnitudes magnitudes) noexcept {
    T ratio = magnitude * inverse_capacity;
    if (!(ratio < T(1))) ratio = T(1);
    const std::size_t cells = static_cast<std::size_t>(magnitudes) - 1;
    return detail::lagrange_stencil((T(1) - std::sqrt(T(1) - ratio)) * T(cells), cells);
}

// CapacitySegments (below) at sizes known at run time.
template <typename T>
struct SegmentView {
    const T* start;
    const T* cells_per_unit;
    const std::size_t* first_node;
    const std::size_t* cells;
    const std::uint16_t* bucket;
};

// bucket[b]: the segment holding D = start[0] + b·4/buckets, found in the
// arithmetic of the look-up below (what the compiler stores in a table).
template <typename T>
constexpr void segment_buckets(const T* start, std::size_t segments, std::size_t buckets, std::uint16_t* bucket) noexcept {
    for (std::size_t b = 0; b < buckets; ++b) {
        const T d = start[0] + static_cast<T>(b) * (T(4) / static_cast<T>(buckets));
        std::size_t g = 0;
        while (g + 1 < segments && d >= start[g + 1]) ++g;
        bucket[b] = static_cast<std::uint16_t>(g);
    }
}

// The flux-limited polar look-up into out[0 .. lanes) (the vector stride);
// inverse_capacity holds 1/C at every angle node, interpolated across them
// as the currents are; returns the capacity of the force's direction, 1
// over that interpolant (the clamp's boundary exactly).
template <typename T, typename Lanes, typename Nodes, typename Magnitudes, typename Segments, typename Buckets>
inline T capacity_polar(const T* AMBC_RESTRICT table, Lanes lanes, Nodes nodes, Magnitudes magnitudes,
                        const T* AMBC_RESTRICT inverse_capacity, const SegmentView<T>& segments, Segments segment_count,
                        Buckets buckets, T f1, T f2, T* AMBC_RESTRICT out) noexcept {
    const std::size_t N = static_cast<std::size_t>(nodes), M = static_cast<std::size_t>(magnitudes);
    const std::size_t S = static_cast<std::size_t>(lanes), G = static_cast<std::size_t>(segment_count);
    const std::size_t B = static_cast<std::size_t>(buckets);
    T d = detail::diamond_angle(f2, f1);
    if (d < segments.start[0]) d += T(4);
    const T buckets_per_unit = T(B) / T(4);
    T b = (d - segments.start[0]) * buckets_per_unit;
    if (!(b > T(0))) b = T(0);
    std::size_t bucket = detail::cell_index(b);
    if (bucket > B - 1) bucket = B - 1;
    std::size_t g = segments.bucket[bucket];
    while (g + 1 < G && d >= segments.start[g + 1]) ++g;
    const auto a = detail::lagrange_stencil((d - segments.start[g]) * segments.cells_per_unit[g], segments.cells[g]);
    std::size_t node[4];
    for (std::size_t q = 0; q < 4; ++q) {
        std::size_t n = segments.first_node[g] + a.first + q;
        node[q] = n >= N ? n - N : n;
    }
    const T inverse_c = (a.weight[0] * inverse_capacity[node[0]] + a.weight[1] * inverse_capacity[node[1]]) +
                        (a.weight[2] * inverse_capacity[node[2]] + a.weight[3] * inverse_capacity[node[3]]);
    const auto m = detail::capacity_stencil(std::sqrt(f1 * f1 + f2 * f2), inverse_c, magnitudes);
    // Along each angle node's row (four adjacent magnitudes), then across the
    // four rows: short sums per output, 8 weights, not 16 products of them.
    const T* row[4];
    for (std::size_t q = 0; q < 4; ++q) row[q] = table + (node[q] * M + m.first) * S;
    for (std::size_t k = 0; k < S; ++k) {
        T along[4];
        for (std::size_t q = 0; q < 4; ++q)
            along[q] = (m.weight[0] * row[q][k] + m.weight[1] * row[q][S + k]) +
                       (m.weight[2] * row[q][2 * S + k] + m.weight[3] * row[q][3 * S + k]);
        out[k] = (a.weight[0] * along[0] + a.weight[1] * along[1]) + (a.weight[2] * along[2] + a.weight[3] * along[3]);
    }
    return T(1) / inverse_c;
}

// The flux-limited line look-up into out[0 .. lanes) (the vector stride),
// 1/C of each ray in inverse_capacity; returns the capacity of the force's
// direction.
template <typename T, typename Lanes, typename Magnitudes>
inline T capacity_line(const T* AMBC_RESTRICT table, Lanes lanes, Magnitudes magnitudes,
                       const T* AMBC_RESTRICT inverse_capacity, T f, T* AMBC_RESTRICT out) noexcept {
    const std::size_t node = f < T(0) ? 1 : 0;
    const auto m = detail::capacity_stencil(f < T(0) ? -f : f, inverse_capacity[node], magnitudes);
    const std::size_t M = static_cast<std::size_t>(magnitudes), S = static_cast<std::size_t>(lanes);
    const T* row = table + (node * M + m.first) * S;
    for (std::size_t k = 0; k < S; ++k)
        out[k] = (m.weight[0] * row[k] + m.weight[1] * row[S + k]) + (m.weight[2] * row[2 * S + k] + m.weight[3] * row[3 * S + k]);
    return T(1) / inverse_capacity[node];
}

}  // namespace detail

// Segments of a flux-limited polar table in diamond angle: segment g starts
// at start[g] (a corner of the capacity C(θ) or a quadrant boundary), has
// cells[g] cells of 1/cells_per_unit[g] each, and its nodes are
// first_node[g] .. first_node[g] + cells[g] (the last one is the next
// segment's first; indices wrap around the circle).
// bucket[b] is the segment holding D = start[0] + b·4/Buckets, so that
// finding the segment costs a multiply and rarely a step, not a search.
inline constexpr std::size_t default_segment_buckets = 256;

template <typename T, std::size_t Segments, std::size_t Buckets = default_segment_buckets>
struct CapacitySegments {
    std::array<T, Segments> start;
    std::array<T, Segments> cells_per_unit;
    std::array<std::size_t, Segments> first_node;
    std::array<std::size_t, Segments> cells;
    std::array<std::uint16_t, Buckets> bucket;
};

// Flux-limited look-up, two dofs: node (a, m) holds the currents at
// |f| = C_a·ρ(m/(Magnitudes − 1)) towards angle node a (ρ above),
// inverse_capacity[a] = 1/C_a. The inverse capacity of the force's direction
// is interpolated with the same angle weights (the capacity, its inverse, is
// written to *capacity_out when asked); a larger magnitude is clamped to it,
// direction kept.
template <typename T, std::size_t Sets, std::size_t Nodes, std::size_t Magnitudes, std::size_t Segments, std::size_t Buckets,
          std::size_t Lanes = Sets>
inline std::array<T, Sets> capacity_polar(const std::array<T, Nodes * Magnitudes * Lanes>& table,
                                          const std::array<T, Nodes>& inverse_capacity,
                                          const CapacitySegments<T, Segments, Buckets>& segments, T f1, T f2,
                                          T* capacity_out = nullptr) noexcept {
    static_assert(Magnitudes >= 4 && Segments >= 1 && Segments < 65536 && Buckets >= 1,
                  "a flux-limited table needs 4 magnitudes and a segment");
    static_assert(Lanes >= Sets, "a table vector holds every set");
    const detail::SegmentView<T> view{segments.start.data(), segments.cells_per_unit.data(), segments.first_node.data(),
                                      segments.cells.data(), segments.bucket.data()};
    std::array<T, Lanes> out{};
    const T c = detail::capacity_polar(table.data(), detail::Fixed<Lanes>{}, detail::Fixed<Nodes>{},
                                       detail::Fixed<Magnitudes>{}, inverse_capacity.data(), view, detail::Fixed<Segments>{},
                                       detail::Fixed<Buckets>{}, f1, f2, out.data());
    if (capacity_out) *capacity_out = c;
    return detail::copy_first_lanes<T, Sets>(out);
}

// Flux-limited look-up, one dof: node 0 is the ray f > 0, node 1 the ray
// f < 0, each as a row of the polar layout; inverse_capacity as above.
template <typename T, std::size_t Sets, std::size_t Magnitudes, std::size_t Lanes = Sets>
inline std::array<T, Sets> capacity_line(const std::array<T, 2 * Magnitudes * Lanes>& table,
                                         const std::array<T, 2>& inverse_capacity, T f, T* capacity_out = nullptr) noexcept {
    static_assert(Magnitudes >= 4, "a flux-limited table needs 4 magnitudes");
    static_assert(Lanes >= Sets, "a table vector holds every set");
    std::array<T, Lanes> out{};
    const T c = detail::capacity_line(table.data(), detail::Fixed<Lanes>{}, detail::Fixed<Magnitudes>{},
                                      inverse_capacity.data(), f, out.data());
    if (capacity_out) *capacity_out = c;
    return detail::copy_first_lanes<T, Sets>(out);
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
