// Iron permeability, fringing and slot leakage (model/pole_path.hpp, issue 16),
// checked against hand calculations on a 1-dof pair of horseshoes, against
// the ideal circuit in their limits (mu_r -> inf, fringing -> 0, leakage -> 0),
// and the double-precision nominal model against the symbolic one on a ring
// with a different path on every pole.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "frontend/spec_reader.hpp"
#include "model/electrical_model.hpp"
#include "model/magnetic_model.hpp"
#include "solve/nominal.hpp"

namespace {

using GiNaC::ex;
constexpr double mu0 = 4e-7 * 3.14159265358979323846;
constexpr double g0 = 1e-3, A = 1e-4, N = 100;

// Two opposed horseshoes on a mass moving along x (as specs/horseshoe1dof.yaml),
// each horseshoe one coil through both its poles; `extra` adds spec blocks.
std::string horseshoes(const std::string& iron_extra, const std::string& extra) {
    return fmt::format(R"(name: hs
parameters: {{g0: 1.0e-3, A: 1.0e-4, N: 100}}
dofs: [x]
pole_defaults: {{area: A, turns: N}}
poles:
  - {{gap: g0 - x}}
  - {{gap: g0 - x}}
  - {{gap: g0 + x}}
  - {{gap: g0 + x}}
circuits: [[1, 2], [3, 4]]
coils:
  resistance: 0.5
  sets: [[1, -2], [3, -4]]
iron:
  saturation: 1.2
{}
{}
amplifier: {{voltage_gain: 100, current_gain: 100, sense_resistance: 1, bus_voltage: 100}}
operating_point: {{currents: [1, 1]}}
)",
                       iron_extra, extra);
}

ambc::model::MagneticModel derive(const std::string& text) {
    return ambc::model::derive(ambc::spec::read_spec_text(text, "hs.yaml"));
}

double value(const ex& e, const ambc::model::MagneticModel& model, double x, double c1, double c2) {
    GiNaC::exmap at{{model.position[0], GiNaC::numeric(x)},
                    {model.currents[0], GiNaC::numeric(c1)},
                    {model.currents[1], GiNaC::numeric(c2)}};
    return ambc::solve::to_double(e.subs(at));
}

// Gap reluctance of a w x l face with its four edges' fringing permeance
// (2 k e/pi) ln(1 + pi r/(2 g)), e = 2 (w + l), and its slope, written out
// from Hanselman's quarter-circle path (model/pole_path.hpp cites it).
double gap_permeance(double g, double k, double w, double l, double r) {
    return A / g + 2 * k * 2 * (w + l) / M_PI * std::log(1 + M_PI * r / (2 * g));
}
double gap_reluctance(double g, double k, double w, double l, double r) { return 1 / (mu0 * gap_permeance(g, k, w, l, r)); }
double gap_reluctance_slope(double g, double k, double w, double l, double r) {
    const double a = M_PI * r / 2;
    const double slope = -A / (g * g) - 2 * k * 2 * (w + l) / M_PI * a / (g * (g + a));
    return -slope / (mu0 * std::pow(gap_permeance(g, k, w, l, r), 2));
}

TEST(CircuitCorrections, HorseshoeForceAndFluxMatchAHandCalculation) {
    // Different iron on the two poles of each horseshoe, fringing on a 8 mm x 12 mm face reaching 3 mm.
    const double mu_r = 800, k = 0.7, w = 8e-3, l = 12e-3, r = 3e-3;
    const double lengths[4] = {0.05, 0.07, 0.04, 0.06}, areas[4] = {1.2e-4, 1.2e-4, 0.9e-4, 1.1e-4};
    const auto model = derive(horseshoes(
        "  permeability: 800\n  path_length: [0.05, 0.07, 0.04, 0.06]\n  path_area: [1.2e-4, 1.2e-4, 0.9e-4, 1.1e-4]",
        "fringing: {factor: 0.7, width: 8e-3, length: 12e-3, reach: 3e-3}"));
    const double x = 2.2e-4, c1 = 1.3, c2 = 0.4;
    const auto iron = [&](int j) { return lengths[j] / (mu0 * mu_r * areas[j]); };
    const double gu = g0 - x, gl = g0 + x;
    // One loop per horseshoe: 2 N c = (R_a + R_b) phi; F = -sum phi^2/2 dR_gap/dx.
    const double phi_u = 2 * N * c1 / (2 * gap_reluctance(gu, k, w, l, r) + iron(0) + iron(1));
    const double phi_l = 2 * N * c2 / (2 * gap_reluctance(gl, k, w, l, r) + iron(2) + iron(3));
    const double force =
        phi_u * phi_u * gap_reluctance_slope(gu, k, w, l, r) - phi_l * phi_l * gap_reluctance_slope(gl, k, w, l, r);
    EXPECT_NEAR(value(model.force[0], model, x, c1, c2), force, 1e-12 * std::abs(force));
    EXPECT_NEAR(value(model.flux[0], model, x, c1, c2), phi_u / A, 1e-12 * phi_u / A);
    EXPECT_NEAR(value(model.flux[1], model, x, c1, c2), -phi_u / A, 1e-12 * phi_u / A);
    EXPECT_NEAR(value(model.flux[2], model, x, c1, c2), phi_l / A, 1e-12 * phi_l / A);
    // At the same currents the iron lowers the force (it drops mmf) and
    // fringing raises it (its permeance grows as the gap closes).
    const auto ideal = derive(horseshoes("", ""));
    const auto iron_only = derive(horseshoes("  permeability: 800\n  path_length: 0.05", ""));
    const auto fringing_only = derive(horseshoes("", "fringing: {factor: 0.7, width: 8e-3, length: 12e-3, reach: 3e-3}"));
    const double f_ideal = value(ideal.force[0], ideal, x, c1, 0);
    EXPECT_LT(value(iron_only.force[0], iron_only, x, c1, 0), 0.95 * f_ideal);
    EXPECT_GT(value(fringing_only.force[0], fringing_only, x, c1, 0), 1.05 * f_ideal);
}

TEST(CircuitCorrections, FringingReachDefaultsToHalfTheFaceWidth) {
    const auto stated = derive(horseshoes("", "fringing: {factor: 0.7, width: 8e-3, length: 12e-3, reach: 4e-3}"));
    const auto by_default = derive(horseshoes("", "fringing: {factor: 0.7, width: 8e-3, length: 12e-3}"));
    const double x = 1.1e-4, c1 = 0.8, c2 = 1.4;
    EXPECT_EQ(value(by_default.force[0], by_default, x, c1, c2), value(stated.force[0], stated, x, c1, c2));
    const auto farther = derive(horseshoes("", "fringing: {factor: 0.7, width: 8e-3, length: 12e-3, reach: 8e-3}"));
    EXPECT_GT(value(farther.force[0], farther, x, c1, 0), value(stated.force[0], stated, x, c1, 0));
}

TEST(CircuitCorrections, TheIdealCircuitIsTheLimit) {
    const auto ideal = derive(horseshoes("", ""));
    const double x = -1.7e-4, c1 = 0.9, c2 = 1.6;
    const double f = value(ideal.force[0], ideal, x, c1, c2);
    // mu_r -> infinity: the iron's share of a pole's reluctance is l/(mu_r A)/(g/A) = 5e-11.
    const auto stiff = derive(horseshoes("  permeability: 1e12\n  path_length: 0.05", ""));
    EXPECT_NEAR(value(stiff.force[0], stiff, x, c1, c2), f, 1e-9 * std::abs(f));
    EXPECT_GT(std::abs(value(stiff.force[0], stiff, x, c1, c2) - f), 0.0);  // a real term, just small
    // Fringing factor 0 is the pole face itself, to round-off.
    const auto flat = derive(horseshoes("", "fringing: {factor: 0, width: 8e-3, length: 12e-3}"));
    EXPECT_NEAR(value(flat.force[0], flat, x, c1, c2), f, 1e-14 * std::abs(f));
    const auto slight = derive(horseshoes("", "fringing: {factor: 1e-9, width: 8e-3, length: 12e-3}"));
    EXPECT_NEAR(value(slight.force[0], slight, x, c1, c2), f, 1e-9 * std::abs(f));
    // Leakage never changes a force; 0 H changes nothing at all.
    const auto leaky = derive(horseshoes("", "leakage: {permeance: 3e-8}"));
    EXPECT_DOUBLE_EQ(value(leaky.force[0], leaky, x, c1, c2), f);
}

TEST(CircuitCorrections, LeakageAddsItsInductanceToEachCoil) {
    // Horseshoe coil: phi = 2 N c/(2 R) through both poles, linked 2 N times,
    // plus the slot: mmf difference 2 N c across P_L, linked by both poles' N
    // turns: L = 2 N^2/R + 4 N^2 P_L.
    const double P_L = 3e-8;
    const auto inductance = [](const ambc::model::MagneticModel& model) {
        const auto e = ambc::model::derive_electrical(model);
        return ambc::solve::to_double(e.inductance_exact(0, 0));
    };
    const double R = gap_reluctance(g0, 0, 1, 1, 1);  // ideal gap, one pole
    const double ideal = inductance(derive(horseshoes("", "")));
    EXPECT_NEAR(ideal, 2 * N * N / R, 1e-12 * ideal);
    const double leaky = inductance(derive(horseshoes("", "leakage: {permeance: 3e-8}")));
    EXPECT_NEAR(leaky - ideal, 4 * N * N * P_L, 1e-12 * leaky);
    EXPECT_DOUBLE_EQ(inductance(derive(horseshoes("", "leakage: {permeance: 0}"))), ideal);
    // No coupling between the two horseshoes, leakage or not: they share no slot.
    const auto e = ambc::model::derive_electrical(derive(horseshoes("", "leakage: {permeance: 3e-8}")));
    EXPECT_TRUE(e.inductance_exact(0, 1).is_zero());
}

// A 6-pole ring, 2 dofs, unequal areas and turns, a different iron path and
// face on every pole: solve/nominal.cpp's double-precision V, X_j and dX_j/dq_k
// (its own closed form) against the symbolic model evaluated at nominal.
TEST(CircuitCorrections, NominalNumbersMatchTheSymbolicModelOnARing) {
    const std::string spec = R"(name: ring6
dofs: [x, y]
pole_defaults: {gap: 1.1e-3 - x*cos(theta) - y*sin(theta)}
poles:
  - {angle: 10*deg, area: 3.0e-4, turns: 120}
  - {angle: 70*deg, area: 4.5e-4, turns: 140}
  - {angle: 130*deg, area: 3.0e-4, turns: 120}
  - {angle: 190*deg, area: 5.0e-4, turns: 100}
  - {angle: 250*deg, area: 3.5e-4, turns: 160}
  - {angle: 310*deg, area: 4.0e-4, turns: 120}
iron:
  saturation: 1.2
  permeability: 1500
  path_length: [0.06, 0.08, 0.05, 0.07, 0.09, 0.065]
  path_area: [3e-4, 3.5e-4, 4e-4, 3e-4, 3.2e-4, 5e-4]
fringing: {factor: 0.8, width: [0.015, 0.016, 0.017, 0.018, 0.019, 0.02], length: 0.02, reach: [4e-3, 5e-3, 6e-3, 7e-3, 8e-3, 9e-3]}
leakage: {permeance: 1e-8}
)";
    const auto model = ambc::model::derive(ambc::spec::read_spec_text(spec, "ring6.yaml"));
    const auto nominal = ambc::solve::evaluate_nominal(model);
    const auto V = ambc::solve::to_double(model.V, model.nominal);
    EXPECT_LT((nominal.V - V).cwiseAbs().maxCoeff(), 1e-13 * V.cwiseAbs().maxCoeff());
    const auto X = model.force_matrices();
    for (std::size_t j = 0; j < model.dof_count; ++j) {
        const auto Xj = ambc::solve::to_double(X[j], model.nominal);
        EXPECT_LT((nominal.X[j] - Xj).cwiseAbs().maxCoeff(), 1e-12 * Xj.cwiseAbs().maxCoeff()) << "X_" << j;
    }
    // dX_j/dq_k against central differences of X_j, evaluated about shifted nominals.
    const double h = 1e-8;  // m: truncation ~ (h/g)^2 = 1e-10 of X
    for (std::size_t k = 0; k < model.dof_count; ++k) {
        auto shifted = model;
        shifted.nominal[model.position[k]] = GiNaC::numeric(h);
        const auto up = ambc::solve::evaluate_nominal(shifted);
        shifted.nominal[model.position[k]] = GiNaC::numeric(-h);
        const auto down = ambc::solve::evaluate_nominal(shifted);
        for (std::size_t j = 0; j < model.dof_count; ++j) {
            const Eigen::MatrixXd dX = (up.X[j] - down.X[j]) / (2 * h);
            EXPECT_LT((nominal.dX[j][k] - dX).cwiseAbs().maxCoeff(), 1e-6 * dX.cwiseAbs().maxCoeff())
                << "dX_" << j << "/dq_" << k;
        }
    }
}

}  // namespace
