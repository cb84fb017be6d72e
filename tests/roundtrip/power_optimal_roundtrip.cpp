// The emitted power-optimal headers, compiled with the controller flags
// (-Werror -Wconversion -Wdouble-promotion, see tests/CMakeLists.txt), run
// back through the base header's force(): the force of the interpolated
// currents is within 0.1% of force_max of the force requested, over a grid far
// finer than the table, for T = double; T = float agrees with it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "horseshoe1dof_power/horseshoe1dof_power_power_optimal.hpp"
#include "radial8_fail8_power/radial8_fail8_power_power_optimal.hpp"
#include "radial8_horseshoes_power/radial8_horseshoes_power_power_optimal.hpp"
#include "radial12_alt_power/radial12_alt_power_power_optimal.hpp"
#include "radial8_power/radial8_power_power_optimal.hpp"

namespace {

TEST(PowerOptimalRoundTrip, EightPoleForceWithinATenthOfAPercent) {
    namespace po = ambc::radial8_power::power_optimal;
    const double fmax = po::force_max<double>;
    double worst = 0;
    for (int a = 0; a < 720; ++a)
        for (int m = 0; m <= 80; ++m) {
            const double theta = (a + 0.41) * 3.14159265358979323846 / 360, s = fmax * m / 80.0;
            const ambc::radial8_power::Position<double> f{{s * std::cos(theta), s * std::sin(theta)}};
            const auto made = ambc::radial8_power::force(po::currents_optimal(f), ambc::radial8_power::nominal_position<double>);
            worst = std::max(worst, std::hypot(made[0] - f[0], made[1] - f[1]) / fmax);
        }
    EXPECT_LT(worst, 1e-3);
    // Default resolution: the table alone fits in 64 KiB.
    EXPECT_LE(sizeof(po::current_table<double>), 64U * 1024U);
}

TEST(PowerOptimalRoundTrip, EightPoleZeroForceIsTheBiasAndFloatAgrees) {
    namespace po = ambc::radial8_power::power_optimal;
    const auto at_zero = po::coil_currents_optimal<double>({{0.0, 0.0}});
    for (std::size_t c = 0; c < ambc::radial8_power::coil_count; ++c) EXPECT_NEAR(at_zero[c], po::bias<double>[c], 1e-12);
    const ambc::radial8_power::Position<float> ff{{123.0f, -211.0f}};
    const ambc::radial8_power::Position<double> fd{{123.0, -211.0}};
    const auto i_f = po::coil_currents_optimal<float>(ff);
    const auto i_d = po::coil_currents_optimal<double>(fd);
    for (std::size_t c = 0; c < ambc::radial8_power::coil_count; ++c) EXPECT_NEAR(static_cast<double>(i_f[c]), i_d[c], 1e-5);
    const auto made = ambc::radial8_power::force<float>(po::currents_optimal<float>(ff),
                                                        ambc::radial8_power::nominal_position<float>);
    EXPECT_NEAR(static_cast<double>(made[0]), 123.0, 0.5);
    // Beyond force_max the magnitude is clamped and the direction kept.
    const auto clamped = ambc::radial8_power::force(po::currents_optimal<double>({{3 * po::force_max<double>, 0.0}}),
                                                    ambc::radial8_power::nominal_position<double>);
    EXPECT_NEAR(clamped[0], po::force_max<double>, 1e-3 * po::force_max<double>);
}

TEST(PowerOptimalRoundTrip, LinearizationBiasMakesNoForceAndTheTableHolds) {
    // Bias scheme `linearization`: at zero force the emitted currents are the
    // bias, and the base header's force() of them is zero; over the range the
    // interpolated currents make the force asked for within 0.1% of force_max.
    namespace r8 = ambc::radial8_fail8_power;
    namespace po = r8::power_optimal;
    const auto at_zero = po::currents_optimal<double>({{0.0, 0.0}});
    const auto zero = r8::force(at_zero, r8::nominal_position<double>);
    const auto unit = r8::force(po::currents_optimal<double>({{po::force_max<double>, 0.0}}), r8::nominal_position<double>);
    EXPECT_LT(std::hypot(zero[0], zero[1]), 1e-12 * std::hypot(unit[0], unit[1]));
    const auto coils = po::coil_currents_optimal<double>({{0.0, 0.0}});
    for (std::size_t c = 0; c < r8::coil_count; ++c) EXPECT_NEAR(coils[c], po::bias<double>[c], 1e-12);
    // Coil 8 failed: its current is zero, and the coil currents reach force() through independent_currents().
    EXPECT_EQ(coils[7], 0.0);
    const auto half = po::coil_currents_optimal<double>({{0.5 * po::force_max<double>, 0.0}});
    const auto through_coils = r8::force(r8::independent_currents(half), r8::nominal_position<double>);
    EXPECT_NEAR(through_coils[0], 0.5 * po::force_max<double>, 1e-3 * po::force_max<double>);
    const double fmax = po::force_max<double>;
    double worst = 0;
    for (int a = 0; a < 720; ++a)
        for (int m = 0; m <= 60; ++m) {
            const double theta = (a + 0.23) * 3.14159265358979323846 / 360, s = fmax * m / 60.0;
            const r8::Position<double> f{{s * std::cos(theta), s * std::sin(theta)}};
            const auto made = r8::force(po::currents_optimal(f), r8::nominal_position<double>);
            worst = std::max(worst, std::hypot(made[0] - f[0], made[1] - f[1]) / fmax);
        }
    EXPECT_LT(worst, 1e-3);
}

TEST(PowerOptimalRoundTrip, OneDofCoversPlusAndMinusForceMax) {
    namespace po = ambc::horseshoe1dof_power::power_optimal;
    const double fmax = po::force_max<double>;
    double worst = 0;
    for (int m = 0; m <= 4000; ++m) {
        const ambc::horseshoe1dof_power::Position<double> f{{-fmax + 2 * fmax * m / 4000.0}};
        const auto made =
            ambc::horseshoe1dof_power::force(po::currents_optimal(f), ambc::horseshoe1dof_power::nominal_position<double>);
        worst = std::max(worst, std::abs(made[0] - f[0]) / fmax);
    }
    EXPECT_LT(worst, 1e-3);
    // Two coils of one pole each: î are the coil currents, so the header
    // holds one table under both names.
    EXPECT_EQ(&po::coil_table<double>, &po::current_table<double>);
    // i2(f) = i1(−f) (power paper, Figure 3).
    const auto plus = po::coil_currents_optimal<double>({{0.3 * fmax}});
    const auto minus = po::coil_currents_optimal<double>({{-0.3 * fmax}});
    EXPECT_NEAR(plus[1], minus[0], 1e-12);
    const auto f_float = po::coil_currents_optimal<float>({{0.3f * po::force_max<float>}});
    EXPECT_NEAR(static_cast<double>(f_float[0]), plus[0], 1e-5);
}

TEST(PowerOptimalRoundTrip, FluxLimitedEightPoleReachesItsCapacityWithinATenthOfAPercent) {
    // The emitted flux-limited table, through the base header's force(): out
    // to the capacity of every direction (not a node direction: offsets),
    // the force asked for within 0.1% of the largest capacity; beyond it, the
    // capacity in the same direction.
    namespace r8 = ambc::radial8_power;
    namespace fl = r8::power_optimal::flux_limited;
    double largest = 0, smallest = 1e300;
    for (double c : fl::capacity_at_node<double>) {
        largest = std::max(largest, c);
        smallest = std::min(smallest, c);
    }
    double worst = 0, worst_clamped = 0;
    for (int a = 0; a < 720; ++a) {
        const double theta = (a + 0.37) * 3.14159265358979323846 / 360;
        const r8::Position<double> u{{std::cos(theta), std::sin(theta)}};
        const double capacity = fl::capacity_toward(u);
        EXPECT_GE(capacity, smallest * (1 - 1e-6));
        EXPECT_LE(capacity, largest * (1 + 1e-6));
        for (int m = 0; m <= 60; ++m) {
            const double s = capacity * m / 60.0;
            const r8::Position<double> f{{s * u[0], s * u[1]}};
            const auto made = r8::force(fl::currents(f), r8::nominal_position<double>);
            worst = std::max(worst, std::hypot(made[0] - f[0], made[1] - f[1]) / largest);
        }
        const auto beyond = r8::force(fl::currents<double>({{2 * capacity * u[0], 2 * capacity * u[1]}}),
                                      r8::nominal_position<double>);
        worst_clamped = std::max(worst_clamped, std::hypot(beyond[0] - capacity * u[0], beyond[1] - capacity * u[1]) / largest);
    }
    EXPECT_LT(worst, 1e-3);
    EXPECT_LT(worst_clamped, 1e-3);
    // Towards a pole about 679 N (unit tests: the continuation), far past
    // the power-optimal table's 400 N and the bias linearization's reach.
    EXPECT_NEAR(fl::capacity_toward<double>({{1.0, 0.0}}), 679.17, 0.01);
    // Zero force: the bias; coil and independent currents agree with each other.
    const auto at_zero = fl::coil_currents<double>({{0.0, 0.0}});
    for (std::size_t c = 0; c < r8::coil_count; ++c)
        EXPECT_NEAR(at_zero[c], r8::power_optimal::bias<double>[c], 1e-12);
    // T = float does no double arithmetic (-Wdouble-promotion) and agrees.
    const auto i_f = fl::coil_currents<float>({{-300.0f, 512.0f}});
    const auto i_d = fl::coil_currents<double>({{-300.0, 512.0}});
    for (std::size_t c = 0; c < r8::coil_count; ++c) EXPECT_NEAR(static_cast<double>(i_f[c]), i_d[c], 1e-4);
}

// The base header's coil_currents() and independent_currents() write
// K_coils out over its nonzero entries (emit/targets/header_emitter.cpp): the same
// numbers as the dense product with the header's K_coils, bit for bit (no
// contraction to fused multiply-adds: -ffp-contract=off, as ambc builds), for
// a Gram-Schmidt K_coils (radial8_power) and a selection with a failed coil
// (radial8_fail8_power); the power-optimal headers convert through them.
template <typename T, typename Api>
void expect_sparse_products_exact() {
    typename Api::template Currents<T> i{};
    typename Api::template CoilCurrents<T> c{};
    const auto& K = Api::template K_coils<T>();
    for (int trial = 0; trial < 50; ++trial) {
        for (std::size_t k = 0; k < i.size(); ++k) i[k] = static_cast<T>(std::sin(1.3 * trial + 0.7 * static_cast<double>(k)) * 3);
        for (std::size_t k = 0; k < c.size(); ++k) c[k] = static_cast<T>(std::cos(0.9 * trial - 1.1 * static_cast<double>(k)) * 2);
        typename Api::template CoilCurrents<T> dense_coils{};
        typename Api::template Currents<T> dense_hat{};
        for (std::size_t r = 0; r < c.size(); ++r)
            for (std::size_t k = 0; k < i.size(); ++k) {
                dense_coils[r] += K[r][k] * i[k];
                dense_hat[k] += K[r][k] * c[r];
            }
        const auto sparse_coils = Api::coil_currents(i);
        for (std::size_t k = 0; k < c.size(); ++k) EXPECT_EQ(sparse_coils[k], dense_coils[k]) << "coil " << k;
        const auto sparse_hat = Api::independent_currents(c);
        for (std::size_t k = 0; k < i.size(); ++k) EXPECT_EQ(sparse_hat[k], dense_hat[k]) << "current " << k;
    }
}

#define AMBC_SPARSE_API(ns)                                                                                         \
    struct ns##_api {                                                                                               \
        template <typename T>                                                                                       \
        using Currents = ambc::ns::Currents<T>;                                                                     \
        template <typename T>                                                                                       \
        using CoilCurrents = ambc::ns::CoilCurrents<T>;                                                             \
        template <typename T>                                                                                       \
        static const auto& K_coils() { return ambc::ns::K_coils<T>; }                                               \
        template <typename T>                                                                                       \
        static auto coil_currents(const Currents<T>& i) { return ambc::ns::coil_currents<T>(i); }                   \
        template <typename T>                                                                                       \
        static auto independent_currents(const CoilCurrents<T>& c) { return ambc::ns::independent_currents<T>(c); } \
    };
AMBC_SPARSE_API(radial8_power)
AMBC_SPARSE_API(radial8_fail8_power)
#undef AMBC_SPARSE_API

TEST(PowerOptimalRoundTrip, SparseCoilProductsAreTheDenseOnesExactly) {
    expect_sparse_products_exact<double, radial8_power_api>();
    expect_sparse_products_exact<float, radial8_power_api>();
    expect_sparse_products_exact<double, radial8_fail8_power_api>();
    expect_sparse_products_exact<float, radial8_fail8_power_api>();
}

}  // namespace

namespace {

// Forces inside both tables' reach, spread over every angle cell.
template <typename Position>
std::vector<Position> spread_forces(double largest) {
    std::vector<Position> out;
    for (int a = 0; a < 97; ++a)
        for (int m = 0; m <= 13; ++m) {
            const double theta = (a + 0.29) * 2 * 3.14159265358979323846 / 97, s = largest * (m + 0.5) / 14;
            out.push_back({{s * std::cos(theta), s * std::sin(theta)}});
        }
    return out;
}

}  // namespace

TEST(PowerOptimalRoundTrip, CurrentAndCoilTablesAreOneInverse) {
    // Each look-up reads its own table (current_table in î, coil_table in
    // coil currents), so that neither pays for a product with K_coils; the
    // two are the same interpolant up to rounding, as interpolation commutes
    // with the linear map between them.
    namespace r8 = ambc::radial8_power;
    namespace po = r8::power_optimal;
    namespace fl = po::flux_limited;
    double worst = 0, worst_flux_limited = 0;
    for (const auto& f : spread_forces<r8::Position<double>>(po::force_max<double>)) {
        const auto coils = po::coil_currents_optimal(f), through = r8::coil_currents(po::currents_optimal(f));
        for (std::size_t c = 0; c < r8::coil_count; ++c) worst = std::max(worst, std::abs(coils[c] - through[c]));
    }
    for (const auto& f : spread_forces<r8::Position<double>>(679.0)) {
        const auto hat = fl::currents(f), through = r8::independent_currents(fl::coil_currents(f));
        for (std::size_t c = 0; c < r8::current_count; ++c)
            worst_flux_limited = std::max(worst_flux_limited, std::abs(hat[c] - through[c]));
    }
    EXPECT_LT(worst, 1e-12);  // [A], currents of a few A
    EXPECT_LT(worst_flux_limited, 1e-12);
    EXPECT_GT(worst + worst_flux_limited, 0.0);  // two tables, not one read twice
}

TEST(PowerOptimalRoundTrip, CoilTableWithAFluxFreePartMakesTheSameForce) {
    // radial12_alt_power: the optimal coil currents have a flux-free part
    // (the NSNS bias over poles of two turn counts), which the î table
    // cannot hold; the two tables still make one force.
    namespace r12 = ambc::radial12_alt_power;
    namespace po = r12::power_optimal;
    double worst = 0, flux_free = 0;
    for (const auto& f : spread_forces<r12::Position<double>>(po::force_max<double>)) {
        const auto coils = po::coil_currents_optimal(f);
        const auto from_coils = r12::force(r12::independent_currents(coils), r12::nominal_position<double>);
        const auto from_hat = r12::force(po::currents_optimal(f), r12::nominal_position<double>);
        worst = std::max(worst, std::hypot(from_coils[0] - from_hat[0], from_coils[1] - from_hat[1]));
        const auto back = r12::coil_currents(po::currents_optimal(f));
        for (std::size_t c = 0; c < r12::coil_count; ++c) flux_free = std::max(flux_free, std::abs(coils[c] - back[c]));
    }
    EXPECT_LT(worst, 1e-9 * po::force_max<double>);
    EXPECT_GT(flux_free, 1e-3);  // [A]: the coil table keeps what î drops
}

TEST(PowerOptimalRoundTrip, PaddingLanesAreZeroAndChangeNoBit) {
    // current_table stores 7 currents in 8 slots (ambc::padded_lane_count):
    // the 8th is 0, and the runtime's look-up over the padded table gives
    // the same bits as over the table without it.
    namespace r8 = ambc::radial8_power;
    namespace po = r8::power_optimal;
    static_assert(po::current_lanes == 8 && r8::current_count == 7);
    constexpr std::size_t vectors = po::current_table<double>.size() / po::current_lanes;
    static std::array<double, vectors * r8::current_count> unpadded{};
    for (std::size_t v = 0; v < vectors; ++v) {
        EXPECT_EQ(po::current_table<double>[v * po::current_lanes + 7], 0.0);
        for (std::size_t c = 0; c < r8::current_count; ++c)
            unpadded[v * r8::current_count + c] = po::current_table<double>[v * po::current_lanes + c];
    }
    const double step = po::force_max<double> / (po::magnitude_count - 1);
    for (const auto& f : spread_forces<r8::Position<double>>(1.1 * po::force_max<double>)) {
        const auto padded = po::currents_optimal(f);
        const auto plain = ambc::hermite_polar<double, r8::current_count, po::angle_count, po::magnitude_count>(
            unpadded, step, f[0], f[1]);
        for (std::size_t c = 0; c < r8::current_count; ++c) ASSERT_EQ(padded[c], plain[c]);
    }
}

TEST(PowerOptimalRoundTrip, SeriesHorseshoesMakeTheForceAtLeastCopperLoss) {
    // radial8_horseshoes_power: four coils of two poles in reverse series.
    // Each table's currents, through the base header's force(), make the
    // force asked for (0.1% of the table's reach); every coil's two poles
    // carry +I and −I; and the power-optimal currents meet the optimality
    // condition of eq 14 by the header's own Jacobian: the cost's gradient
    // c − c_o lies in the span of the force's gradients (K_coils = I here,
    // so î are the coil currents), within the table's interpolation error.
    namespace rh = ambc::radial8_horseshoes_power;
    namespace po = rh::power_optimal;
    namespace fl = po::flux_limited;
    static_assert(rh::coil_count == 4 && rh::current_count == 4 && rh::pole_count == 8);
    const double fmax = po::force_max<double>;
    double worst = 0, worst_stationarity = 0, worst_series = 0;
    for (const auto& f : spread_forces<rh::Position<double>>(fmax)) {
        const auto coils = po::coil_currents_optimal(f);
        const auto hat = rh::independent_currents(coils);
        const auto made = rh::force(hat, rh::nominal_position<double>);
        worst = std::max(worst, std::hypot(made[0] - f[0], made[1] - f[1]) / fmax);
        const auto poles = rh::pole_currents_of_coils(coils);
        for (std::size_t k = 0; k < rh::coil_count; ++k)
            worst_series = std::max(worst_series, std::abs(poles[2 * k] + poles[2 * k + 1]));
        if (std::hypot(f[0], f[1]) < 0.2 * fmax) continue;
        // Least squares λ for g = J'λ (2 × 2 normal equations), then the residual's share of |g|.
        const auto J = rh::force_current_jacobian(hat, rh::nominal_position<double>);
        std::array<double, 4> g{};
        for (std::size_t c = 0; c < 4; ++c) g[c] = coils[c] - po::bias<double>[c];
        double a00 = 0, a01 = 0, a11 = 0, b0 = 0, b1 = 0, gg = 0;
        for (std::size_t c = 0; c < 4; ++c) {
            a00 += J[0][c] * J[0][c];
            a01 += J[0][c] * J[1][c];
            a11 += J[1][c] * J[1][c];
            b0 += J[0][c] * g[c];
            b1 += J[1][c] * g[c];
            gg += g[c] * g[c];
        }
        const double det = a00 * a11 - a01 * a01;
        const double l0 = (a11 * b0 - a01 * b1) / det, l1 = (a00 * b1 - a01 * b0) / det;
        double rr = 0;
        for (std::size_t c = 0; c < 4; ++c) {
            const double r = g[c] - J[0][c] * l0 - J[1][c] * l1;
            rr += r * r;
        }
        worst_stationarity = std::max(worst_stationarity, std::sqrt(rr / gg));
    }
    EXPECT_LT(worst, 1e-3);
    EXPECT_EQ(worst_series, 0.0);
    EXPECT_LT(worst_stationarity, 1e-3);
    // Zero force: the bias, {c, c, c, c} (NSNS over the poles, each coil's
    // series sign included).
    const auto at_zero = po::coil_currents_optimal<double>({{0.0, 0.0}});
    for (std::size_t c = 0; c < rh::coil_count; ++c) EXPECT_NEAR(at_zero[c], po::bias<double>[c], 1e-12);
    // The flux-limited table out to each direction's capacity, not a node direction.
    double largest = 0;
    for (double c : fl::capacity_at_node<double>) largest = std::max(largest, c);
    double worst_flux_limited = 0;
    for (int a = 0; a < 360; ++a) {
        const double theta = (a + 0.37) * 3.14159265358979323846 / 180;
        const rh::Position<double> u{{std::cos(theta), std::sin(theta)}};
        const double capacity = fl::capacity_toward(u);
        for (int m = 0; m <= 40; ++m) {
            const rh::Position<double> f{{capacity * m / 40.0 * u[0], capacity * m / 40.0 * u[1]}};
            const auto made = rh::force(fl::currents(f), rh::nominal_position<double>);
            worst_flux_limited = std::max(worst_flux_limited, std::hypot(made[0] - f[0], made[1] - f[1]) / largest);
        }
    }
    EXPECT_LT(worst_flux_limited, 1e-3);
    EXPECT_GT(largest, 1.5 * fmax);  // past the power-optimal table's reach
    // One array for both look-ups: the coil table is the î table.
    EXPECT_EQ(static_cast<const void*>(&po::coil_table<double>), static_cast<const void*>(&po::current_table<double>));
}
