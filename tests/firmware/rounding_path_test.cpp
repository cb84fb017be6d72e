// ambc/interpolation.hpp finds a stencil's first node and a coordinate's
// offset from it (stencil_start: a Hermite cell and its fraction, the first
// node of a Lagrange stencil) by std::trunc where the target is known to round in one
// instruction, and by a conversion to int and back elsewhere, as on x86-64
// at its SSE2 baseline, where the compiler and the other tests are built. This program is built with
// -msse4.1, so it runs the trunc path, and holds it to the baseline's
// formulas bit for bit over every kind of coordinate a look-up passes it
// (its own executable: in one with the other tests, the linker would keep
// one of the two definitions of the same inline function).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "ambc/interpolation.hpp"

static_assert(ambc::detail::rounds_in_one_instruction, "built to run the std::trunc path: needs -msse4.1");

namespace {

template <typename T>
void expect_same_split(T v, std::size_t last_cell) {
    std::size_t index = ambc::detail::cell_index(v);
    if (index > last_cell) index = last_cell;
    const T fraction = v - static_cast<T>(index);
    const auto split = ambc::detail::stencil_start(v, 0, last_cell);
    EXPECT_EQ(split.index, index) << v;
    EXPECT_EQ(std::memcmp(&split.offset, &fraction, sizeof(T)), 0) << v << " in cells up to " << last_cell;
    // A Lagrange stencil over a row of last_cell + 1 cells (it needs three).
    const std::size_t cells = last_cell + 1;
    if (cells < 3) return;
    std::size_t first = index > 0 ? index - 1 : 0;
    if (first > cells - 3) first = cells - 3;
    const T a = v - static_cast<T>(first), b = a - T(1), d = a - T(2), e = a - T(3);
    constexpr T sixth = T(1) / T(6), half = T(1) / T(2);
    const T ab = a * b, de = d * e;
    const T weight[4] = {(b * -sixth) * de, (a * half) * de, ab * (e * -half), ab * (d * sixth)};
    const auto stencil = ambc::detail::lagrange_stencil(v, cells);
    EXPECT_EQ(stencil.first, first) << v;
    EXPECT_EQ(std::memcmp(stencil.weight, weight, sizeof weight), 0) << v << " in a row of " << cells << " cells";
}

template <typename T>
void expect_same_splits() {
    for (std::size_t last : {std::size_t{0}, std::size_t{1}, std::size_t{8}, std::size_t{23}, std::size_t{359}}) {
        const T top = static_cast<T>(last + 1);
        for (int k = 0; k <= 4000; ++k) expect_same_split(top * static_cast<T>(k) / T(4000), last);
        for (std::size_t c = 0; c <= last + 1; ++c) {  // nodes and either side of them
            const T node = static_cast<T>(c);
            expect_same_split(node, last);
            if (c > 0) expect_same_split(std::nextafter(node, T(0)), last);
            if (c <= last) expect_same_split(std::nextafter(node, top), last);
        }
        expect_same_split(std::numeric_limits<T>::denorm_min(), last);
    }
}

TEST(RoundingPath, TruncSplitsACoordinateAsTheIntConversionDoes) {
    if (!__builtin_cpu_supports("sse4.1")) GTEST_SKIP() << "this processor has no SSE4.1";
    expect_same_splits<double>();
    expect_same_splits<float>();
}

}  // namespace
