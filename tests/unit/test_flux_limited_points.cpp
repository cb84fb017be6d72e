// The flux-limited continuation landing on requested magnitudes (the points a
// flux-limited table would store): each one a KKT point of the constrained
// problem on its own active set, with every flux within B_sat, the held rows
// at exactly B_sat and multipliers of the sign of a minimum; and the same
// points whether asked for or passed on the way.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "example_compilations.hpp"
#include "pipeline.hpp"
#include "solve/nominal.hpp"
#include "solve/power_optimal/direct_minimisation.hpp"
#include "solve/power_optimal/flux_limited_table.hpp"
#include "solve/power_optimal/kkt.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

namespace {

using Eigen::VectorXd;
using namespace ambc;
using namespace ambc::solve;

TEST(FluxLimitedPoints, StopsAreConstrainedKktPointsWithinBSat) {
    const Compilation& c = ambc::test_examples::radial8_power_compilation();
    const auto& p = c.power_optimal->problem;
    const FluxMap flux = flux_map(c.model, c.nominal);
    for (double theta : {0.0, 0.3, std::numbers::pi / 8, 1.0}) {
        VectorXd u(2);
        u << std::cos(theta), std::sin(theta);
        const std::vector<double> stops = {0.0, 150.0, 420.0, 500.0, 600.0, 650.0, 5000.0};
        const auto ray = trace_flux_limited(p, flux, u, 2250.0, 200, stops);
        // 5000 N is past every direction's capacity (about 680-716 N): not returned.
        ASSERT_EQ(ray.stop_points.size(), stops.size() - 1) << theta;
        bool some_held = false;
        for (const auto& point : ray.stop_points) {
            const VectorXd f = point.magnitude * u;
            const FluxLimitedCheck check = check_flux_limited_point(p, flux, f, point);
            EXPECT_LE(check.residual, 1e-10) << theta << " " << point.magnitude;
            EXPECT_LE(check.max_flux_ratio, 1 + 1e-9) << theta << " " << point.magnitude;
            EXPECT_TRUE(check.multiplier_signs) << theta << " " << point.magnitude;
            for (std::size_t q = 0; q < point.active.size(); ++q) {
                const double b = flux.per_current.row(point.active[q].row).dot(point.currents);
                EXPECT_NEAR(b, point.active[q].sign * flux.saturation, 1e-9 * flux.saturation);
            }
            some_held = some_held || !point.active.empty();
        }
        // Past the unconstrained map's saturation (412 N towards a pole) some row is held.
        EXPECT_TRUE(some_held) << theta;
        EXPECT_TRUE(ray.stop_points.front().active.empty());
        // Landing on a stop does not change the branch: the capacity agrees
        // with a run without stops (both stop where the KKT matrix turns singular).
        const auto plain = trace_flux_limited(p, flux, u, 2250.0, 200);
        EXPECT_NEAR(ray.capacity, plain.capacity, 1e-6 * plain.capacity) << theta;
        const FluxLimitedCheck end = check_flux_limited_point(p, flux, ray.end.magnitude * u, ray.end);
        EXPECT_LE(end.max_flux_ratio, 1 + 1e-9);
    }
}

TEST(FluxLimitedPoints, ChordCorrectorLandsWhereFullNewtonDoes) {
    // The trace corrects a step first with J factored at the point the step
    // leaves (kkt_newton's chord setting): from that prediction it reaches
    // the point the trace's own full-Newton landing gives, with the same
    // rows held, to round-off.
    const Compilation& c = ambc::test_examples::radial8_power_compilation();
    const auto& p = c.power_optimal->problem;
    const FluxMap flux = flux_map(c.model, c.nominal);
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    VectorXd u(2);
    u << std::cos(0.3), std::sin(0.3);
    const double from_at = 600.0, to_at = 611.25;  // one step of 2250/200 apart, both rows held
    const auto ray = trace_flux_limited(p, flux, u, 2250.0, 200, {from_at, to_at});
    ASSERT_EQ(ray.stop_points.size(), 2U);
    const auto& from = ray.stop_points[0];
    const auto& to = ray.stop_points[1];
    ASSERT_FALSE(from.active.empty());
    ASSERT_EQ(from.active.size(), to.active.size());
    for (std::size_t q = 0; q < from.active.size(); ++q) ASSERT_EQ(from.active[q].row, to.active[q].row);
    const auto a = static_cast<Eigen::Index>(from.active.size());
    VectorXd z(s + k + a);
    z << from.currents, from.multipliers, from.flux_multipliers;
    const KktConditions conditions{p, &flux, from.active};
    Eigen::MatrixXd j;
    conditions.evaluate(from_at * u, z, nullptr, &j);
    const EquilibratedLu lu(j);
    VectorXd rhs = VectorXd::Zero(z.size());
    rhs.segment(s, k) = u;
    z += (to_at - from_at) * lu.solve(rhs);
    KktNewtonSettings chord;
    chord.chord = &lu;
    chord.measure = [](const VectorXd& r, const VectorXd&) { return r.lpNorm<Eigen::Infinity>(); };
    chord.only_improving_below = chord.accept_at_most = 1e-12 * to_at;
    chord.stall_ratio = 0.5;
    EXPECT_EQ(kkt_newton(conditions, to_at * u, z, chord).outcome, KktNewtonOutcome::converged);
    EXPECT_LE((z.head(s) - to.currents).lpNorm<Eigen::Infinity>(), 1e-12 * p.bias.lpNorm<Eigen::Infinity>());
    EXPECT_LE((z.segment(s, k) - to.multipliers).lpNorm<Eigen::Infinity>(), 1e-9 * to.multipliers.lpNorm<Eigen::Infinity>());
}

}  // namespace

namespace {

TEST(FluxLimitedPoints, TwelvePoleTraceLandsOnEveryStopWhereBranchesOfMinimaEnd) {
    // specs/radial12_alt_power.yaml: poles of two sizes and turn counts. Along
    // these directions the branch of minima the trace follows ends short of
    // the capacity: towards 48° the multiplier of back iron 3-4 reaches zero
    // near 573 N where, released, the row would cross B_sat (no minimum on
    // either active set past it); towards 11.6° the branch with pole 1 held
    // folds at 487 N with the gradients still independent. The trace lands
    // on another branch there; every stop a table of 24 magnitudes asks for
    // is a KKT point within B_sat with the multipliers of a minimum, and
    // agrees with the direct minimisation (started from the bias, no
    // continuation) away from the force bands where two minima coexist.
    const Compilation& c = ambc::test_examples::radial12_alt_power_compilation();
    const auto& p = c.power_optimal->problem;
    const FluxMap flux = flux_map(c.model, c.nominal);
    // No force exceeds every pole at B_sat pulling one way (the compiler's bound).
    double bound = 0;
    for (const auto& pole : c.model.actuator.poles) bound += to_double(pole.area);
    bound *= flux.saturation * flux.saturation / (8e-7 * std::numbers::pi);
    struct Case {
        double theta;
        std::vector<double> direct_at;  // single-minimum forces [N], and the capacity
    };
    const double to_rad = std::numbers::pi / 180;
    const std::vector<Case> cases = {
        {std::atan2(0.745244, 0.666792), {450.0, 500.0, 600.0, 643.9}},  // the direction whose 643.9 N node was lost
        {11.570173591090212 * to_rad, {450.0, 600.0, 800.0}},
        {-7.913561380631492 * to_rad, {600.0, 900.0}},
        {59.105105082156626 * to_rad, {600.0, 850.0}},
    };
    for (const auto& test : cases) {
        VectorXd u(2);
        u << std::cos(test.theta), std::sin(test.theta);
        const auto plain = trace_flux_limited(p, flux, u, bound, 200);
        std::vector<double> stops;
        for (int m = 1; m + 1 < 24; ++m) stops.push_back(plain.capacity * flux_limited_rho(m / 23.0));
        const auto ray = trace_flux_limited(p, flux, u, bound, 200, stops);
        ASSERT_EQ(ray.stop_points.size(), stops.size()) << test.theta;
        EXPECT_NEAR(ray.capacity, plain.capacity, 1e-6 * plain.capacity) << test.theta;
        for (const auto& point : ray.stop_points) {
            const FluxLimitedCheck check = check_flux_limited_point(p, flux, point.magnitude * u, point);
            EXPECT_LE(check.residual, 1e-10) << test.theta << " " << point.magnitude;
            EXPECT_LE(check.max_flux_ratio, 1 + 1e-9) << test.theta << " " << point.magnitude;
            EXPECT_TRUE(check.multiplier_signs) << test.theta << " " << point.magnitude;
        }
        std::vector<double> forces = test.direct_at;
        forces.push_back(ray.stop_points.back().magnitude);  // the last node before the capacity
        for (double f : forces) {
            const auto at = trace_flux_limited(p, flux, u, bound, 200, {f});
            ASSERT_EQ(at.stop_points.size(), 1U) << test.theta << " " << f;
            const DirectResult direct = direct_minimise(p, f * u, &flux);
            EXPECT_LE(direct.flux_ratio, 1 + 1e-9);
            const VectorXd& traced = at.stop_points[0].currents;
            EXPECT_LT((direct.currents - traced).norm() / traced.norm(), 1e-6) << test.theta << " " << f;
        }
    }
}

}  // namespace
