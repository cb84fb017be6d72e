// The closed loop's poles and verdicts (issue 24), each case first seen wrong:
//  * the poles of loops beyond the paper (filter poles, lead/lag, a PID over a
//    low pass, a 2-dof radial loop with sensor lags, 3 dofs, discrete
//    controllers, sampled loops) against the test's own assembly of plant,
//    sensor and controller (its own controllable-canonical realisation, its
//    own zero-order hold and Tustin), solved by GNU Octave's eig, which
//    balances: to 1e-6 relative;
//  * the loops the old solver called UNSTABLE with poles of exactly 0, or
//    "stable" with poles of -inf, and the specs it let through to "fails its
//    independent check": now solved right, or refused with a positioned error
//    saying why;
//  * an unstable loop warns at the controller; exact zeros of K_x are 0.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/spec_reader.hpp"
#include "pipeline.hpp"
#include "solve/dynamics/eigenvalues.hpp"
#include "solve/nominal.hpp"

namespace {

using ambc::SpecError;
using cd = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXd;

std::string read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string with(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

const std::string thrust = read(std::string(AMBC_SOURCE_DIR) + "/specs/thrust.yaml");
const std::string thrust_law = "transfer_function: (0.00096*s^2 + 0.8*s + 1)/(8e-8*s^3 + 0.00064*s^2 + s)";
// The paper's thrust loop with a 7500 V/m sensor (issue 24's first case).
const std::string thrust7500 = with(thrust, "gain: 15000   # V/m", "gain: 7500");

ambc::Compilation compile_text(const std::string& text, const std::string& name) {
    return ambc::compile_actuator(ambc::spec::read_spec_text(text, name + ".yaml"));
}

std::string first_error(const std::string& text, const std::string& name) {
    try {
        (void)compile_text(text, name);
        return "(compiled)";
    } catch (const SpecError& e) {
        return e.diagnostics().front().str();
    }
}

// ---- the test's own loop ---------------------------------------------------

// Controllable canonical form of one SISO law (ascending coefficients): the
// transpose of the observer form ambc realises, built here from the IR's
// coefficients alone.
struct Realisation {
    MatrixXd A, B, C, D;
};
Realisation canonical(std::vector<double> num, std::vector<double> den) {
    while (den.size() > 1 && den.back() == 0.0) den.pop_back();
    const double lead = den.back();
    for (auto& c : num) c /= lead;
    for (auto& c : den) c /= lead;
    const auto n = static_cast<Index>(den.size() - 1);
    num.resize(den.size(), 0.0);
    Realisation r{MatrixXd::Zero(n, n), MatrixXd::Zero(n, 1), MatrixXd::Zero(1, n), MatrixXd::Zero(1, 1)};
    const double direct = num.back();
    r.D(0, 0) = direct;
    for (Index i = 0; i < n; ++i) {
        if (i + 1 < n) r.A(i, i + 1) = 1.0;
        r.A(n - 1, i) = -den[static_cast<std::size_t>(i)];
        r.C(0, i) = num[static_cast<std::size_t>(i)] - direct * den[static_cast<std::size_t>(i)];
    }
    if (n > 0) r.B(n - 1, 0) = 1.0;
    return r;
}

// Everything Octave needs: the measured plant (plant + sensor lags), the
// distribution, the controller (one law per dof, block diagonal) and how the
// loop is closed: 0 continuous, 1 sampled (plant by zero-order hold,
// controller by Tustin), 2 a controller in z (plant by zero-order hold).
struct OwnLoop {
    MatrixXd Ag, Bg, Cg, T, Ac, Bc, Cc, Dc;
    int kind = 0;
    double h = 0.0;
};

OwnLoop own_loop(const ambc::Compilation& c, bool static_stiffness, int kind) {
    const auto& model = c.model;
    const auto& el = *model.actuator.electrical;
    const auto& stage = *c.electrical;
    const auto& a = *stage.closed_loop;
    const auto p = static_cast<Index>(model.dof_count);
    const auto m = stage.numbers.L.rows();
    // The plant as ambc derived it (held to the coil equations by solve/dynamics_check):
    // the static-K_x model is ambc's with the back-EMF removed, so rebuild that here.
    ambc::solve::ElectricalNumbers numbers = stage.numbers;
    if (static_stiffness) numbers.E.setZero();
    const auto plant = static_stiffness ? *ambc::solve::build_dynamics(model, numbers).plant : *stage.dynamics.plant;
    const Index np = plant.A.rows();
    std::vector<Index> lagged;
    for (Index k = 0; k < p; ++k)
        if (el.sensor->bandwidth_hz[static_cast<std::size_t>(k)]) lagged.push_back(k);
    const auto ns = static_cast<Index>(lagged.size());
    OwnLoop o;
    o.Ag = MatrixXd::Zero(np + ns, np + ns);
    o.Ag.topLeftCorner(np, np) = plant.A;
    o.Bg = MatrixXd::Zero(np + ns, m);
    o.Bg.topRows(np) = plant.B.leftCols(m);
    o.Cg = MatrixXd::Zero(p, np + ns);
    for (Index k = 0; k < p; ++k) {
        const double gain = ambc::solve::to_double(el.sensor->gain[static_cast<std::size_t>(k)]);
        o.Cg.block(k, 0, 1, np) = gain * plant.C.row(k);  // q is the plant's first p outputs
    }
    for (Index i = 0; i < ns; ++i) {
        const Index k = lagged[static_cast<std::size_t>(i)];
        const double w = 2 * M_PI * ambc::solve::to_double(*el.sensor->bandwidth_hz[static_cast<std::size_t>(k)]);
        o.Ag.block(np + i, 0, 1, np) = w * o.Cg.block(k, 0, 1, np);
        o.Ag(np + i, np + i) = -w;
        o.Cg.row(k).setZero();
        o.Cg(k, np + i) = 1.0;
    }
    o.T = a.distribution;
    // One law per dof: the diagonal of the IR's controller matrix.
    std::vector<Realisation> laws;
    Index states = 0;
    for (Index k = 0; k < p; ++k) {
        const auto& tf = el.controller->matrix[static_cast<std::size_t>(k)][static_cast<std::size_t>(k)];
        std::vector<double> num, den;
        for (const auto& x : tf.numerator) num.push_back(ambc::solve::to_double(x));
        for (const auto& x : tf.denominator) den.push_back(ambc::solve::to_double(x));
        laws.push_back(canonical(num, den));
        states += laws.back().A.rows();
    }
    o.Ac = MatrixXd::Zero(states, states);
    o.Bc = MatrixXd::Zero(states, p);
    o.Cc = MatrixXd::Zero(p, states);
    o.Dc = MatrixXd::Zero(p, p);
    Index at = 0;
    for (Index k = 0; k < p; ++k) {
        const auto& r = laws[static_cast<std::size_t>(k)];
        const Index n = r.A.rows();
        if (n > 0) {
            o.Ac.block(at, at, n, n) = r.A;
            o.Bc.block(at, k, n, 1) = r.B;
            o.Cc.block(k, at, 1, n) = r.C;
        }
        o.Dc(k, k) = r.D(0, 0);
        at += n;
    }
    o.kind = kind;
    if (kind > 0) o.h = 1.0 / ambc::solve::to_double(*el.amplifier.sample_rate);
    return o;
}

std::string octave_matrix(const MatrixXd& m) {
    if (m.size() == 0) return fmt::format("zeros({}, {})", m.rows(), m.cols());
    std::string s = "[";
    for (Index r = 0; r < m.rows(); ++r) {
        for (Index c = 0; c < m.cols(); ++c) s += fmt::format("{:.17g}{}", m(r, c), c + 1 < m.cols() ? " " : "");
        s += r + 1 < m.rows() ? ";" : "]";
    }
    return s;
}

// Octave solves every loop in one run: eig (balanced), and for a sampled loop ln(z)/T.
std::map<std::string, std::vector<cd>> octave_poles(const std::map<std::string, OwnLoop>& loops) {
    const std::string dir = testing::TempDir();
    const std::string script = dir + "ambc_closed_loop_cases.m", out = dir + "ambc_closed_loop_poles.txt";
    std::ofstream s(script);
    s << "f = fopen('" << out << "', 'w');\n";
    for (const auto& [name, o] : loops) {
        s << "Ag = " << octave_matrix(o.Ag) << "; Bg = " << octave_matrix(o.Bg) << "; Cg = " << octave_matrix(o.Cg)
          << "; T = " << octave_matrix(o.T) << ";\n";
        s << "Ac = " << octave_matrix(o.Ac) << "; Bc = " << octave_matrix(o.Bc) << "; Cc = " << octave_matrix(o.Cc)
          << "; Dc = " << octave_matrix(o.Dc) << "; h = " << fmt::format("{:.17g}", o.h) << "; kind = " << o.kind << ";\n";
        s << "if kind > 0\n"
             "  n = rows(Ag); k = columns(Bg); M = expm([Ag, Bg; zeros(k, n + k)] * h); Ag = M(1:n, 1:n); Bg = M(1:n, n+1:end);\n"
             "end\n"
             "if kind == 1 && rows(Ac) > 0\n"
             "  I = eye(rows(Ac)); W = inv(I - Ac * h / 2);\n"
             "  Dc = Dc + Cc * W * Bc * h / 2; Cc = Cc * W; Bc = W * Bc * h; Ac = W * (I + Ac * h / 2);\n"
             "end\n"
             "e = eig([Ag - Bg * T * Dc * Cg, Bg * T * Cc; -Bc * Cg, Ac]);\n"
             "if kind > 0, e = log(e) / h; end\n";
        s << "for i = 1:numel(e), fprintf(f, '" << name << " %.17g %.17g\\n', real(e(i)), imag(e(i))); end\n";
    }
    s << "fclose(f);\n";
    s.close();
    std::remove(out.c_str());
    const std::string command = "'" + std::string(AMBC_OCTAVE) + "' -q --no-gui --no-window-system '" + script + "' > /dev/null 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::map<std::string, std::vector<cd>> poles;
    std::ifstream in(out);
    std::string name;
    double re = 0, im = 0;
    while (in >> name >> re >> im) poles[name].emplace_back(re, im);
    return poles;
}

// Each of ambc's poles against the nearest of Octave's (each used once).
double worst_relative_difference(const std::vector<cd>& ambc, std::vector<cd> octave) {
    EXPECT_EQ(ambc.size(), octave.size());
    double worst = 0.0;
    for (const auto& p : ambc) {
        if (octave.empty()) return 1.0;
        std::size_t best = 0;
        for (std::size_t i = 1; i < octave.size(); ++i)
            if (std::abs(octave[i] - p) < std::abs(octave[best] - p)) best = i;
        worst = std::max(worst, std::abs(octave[best] - p) / std::abs(octave[best]));
        octave.erase(octave.begin() + static_cast<long>(best));
    }
    return worst;
}

struct Case {
    std::string name, text;
};

// Loops beyond the paper, each stable or not as it comes: the verdict must follow the poles.
std::vector<Case> cases() {
    const std::string quad4 = read(std::string(AMBC_TESTS_DIR) + "/dynamics/quad4_amplifier.yaml");
    std::vector<Case> c;
    c.push_back({"thrust7500", thrust7500});
    // The compensator times a first-order low pass at 1e5 rad/s (16 kHz): UNSTABLE with 9 poles at 0 before.
    c.push_back({"thrust_lowpass", with(thrust7500, thrust_law, thrust_law + "/(1 + s/1e5)")});
    c.push_back({"thrust_leadlag", with(thrust7500, thrust_law, thrust_law + "*(1 + s/500)/(1 + s/600)")});
    c.push_back({"thrust_pid_lowpass",
                 with(thrust7500, thrust_law, "transfer_function: (0.8 + 1/s + 0.00096*s/(1 + s/8000))/(1 + s/1e5)")});
    // Two filter poles and a sensor lag beside the paper's sensor.
    c.push_back({"thrust_two_filters", with(with(thrust, thrust_law, thrust_law + "/(1 + s/2e4)^2"), "gain: 15000   # V/m",
                                            "gain: 15000\n  bandwidth: 8000")});
    // A discrete law (a PID in z with a computation delay) on the thrust bearing.
    c.push_back({"thrust_discrete", with(thrust7500, thrust_law,
                                         "discrete: (0.8 + 1/20000*z/(z - 1) + 0.00096*20000*(z - 1)/(z + 0.2))/z")});
    // The radial 2-dof test actuator: PID per dof over 5 kHz sensor lags, sampled at 10 kHz.
    c.push_back({"quad4_pid", quad4});
    c.push_back({"quad4_filtered", with(quad4, "x: {pid: {kp: 0.143, ki: 1.4, kd: 2.2e-4, derivative_cutoff: 1500}}",
                                        "x: {transfer_function: (0.143 + 1.4/s + 2.2e-4*s/(1 + s/9425))/(1 + s/3e4)}")});
    c.push_back({"quad4_discrete",
                 with(with(quad4, "x: {pid: {kp: 0.143, ki: 1.4, kd: 2.2e-4, derivative_cutoff: 1500}}",
                           "x: {discrete: 0.143 + 1.4/10000*z/(z - 1) + 2.2e-4*10000*(z - 1)/(z + 0.05)}"),
                      "y: {pid: {kp: 0.143, ki: 1.4, kd: 2.2e-4, derivative_cutoff: 1500}}",
                      "y: {discrete: 0.143 + 1.4/10000*z/(z - 1) + 2.2e-4*10000*(z - 1)/(z + 0.05)}")});
    // Three dofs (x, y and a rotation) on the 6-pole stator of bias paper Example 3, a PD over a low pass on each.
    std::string threedof = read(std::string(AMBC_SOURCE_DIR) + "/specs/threedof.yaml");
    threedof = with(threedof, "name: threedof", "name: threedof_loop");
    threedof = with(threedof, "iron:\n  saturation: 1.2", "");
    threedof += "coils: {resistance: 0.5}\n"
                "amplifier: {voltage_gain: 0.1*(3000*s + 30000)/s, current_gain: (3000*s + 30000)/s, sense_resistance: 0.1, "
                "sample_rate: 20000}\n"
                "operating_point: {currents: [2, 3, 1, -2, -3, -1]}\n"
                "plant: {inertia: [2, 2, 0.01]}\n"
                "sensor: {gain: [10000, 10000, 250]}\n"
                "controller: {transfer_function: (0.3 + 1/s + 6e-4*s)/(1 + s/6000)^2}\n";
    c.push_back({"threedof_loop", threedof});
    return c;
}

TEST(ClosedLoopPoles, AgreeWithTheTestsOwnLoopSolvedByOctave) {
    ASSERT_FALSE(std::string(AMBC_OCTAVE).empty() || std::string(AMBC_OCTAVE).find("NOTFOUND") != std::string::npos);
    std::map<std::string, OwnLoop> loops;
    std::map<std::string, const ambc::solve::ClosedLoopModel*> models;
    std::vector<ambc::Compilation> compiled;
    compiled.reserve(32);
    for (const auto& c : cases()) {
        SCOPED_TRACE(c.name);
        compiled.push_back(compile_text(c.text, c.name));
        const auto& a = *compiled.back().electrical->closed_loop;
        const int kind = a.discrete_controller ? 2 : 0;
        loops[c.name + "/band_limited"] = own_loop(compiled.back(), false, kind);
        models[c.name + "/band_limited"] = &a.band_limited;
        loops[c.name + "/static"] = own_loop(compiled.back(), true, kind);
        models[c.name + "/static"] = &a.static_stiffness;
        if (a.sampled) {
            loops[c.name + "/sampled"] = own_loop(compiled.back(), false, 1);
            models[c.name + "/sampled"] = &*a.sampled;
        }
    }
    const auto octave = octave_poles(loops);
    int stable = 0, unstable = 0;
    for (const auto& [name, model] : models) {
        SCOPED_TRACE(name);
        ASSERT_TRUE(octave.count(name)) << "Octave wrote no poles";
        const double worst = worst_relative_difference(model->poles, octave.at(name));
        std::printf("%-30s %2zu poles, %s, largest difference from Octave %.2g relative\n", name.c_str(), model->poles.size(),
                    model->stable ? "stable" : "UNSTABLE", worst);
        EXPECT_LE(worst, 1e-6);
        bool all_left = true;
        for (const auto& p : octave.at(name)) all_left = all_left && p.real() < 0;
        EXPECT_EQ(model->stable, all_left);
        (model->stable ? stable : unstable)++;
    }
    EXPECT_GE(stable, 15);  // most of these loops are stable: the cases test the poles, not only the verdict
    EXPECT_GE(unstable, 1);
}

// The first case: the slow poles of the 7500 V/m thrust loop, where
// the unbalanced solver was off; LAPACK's balanced dgeev is the reference, here
// called directly on ambc's own emitted loop matrix.
TEST(ClosedLoopPoles, VerifiedPolesCarryTheirErrorEstimate) {
    const auto c = compile_text(thrust7500, "thrust7500");
    const auto& m = c.electrical->closed_loop->band_limited;
    const auto v = ambc::solve::verified_eigenvalues(m.closed.A);
    ASSERT_TRUE(v.accurate);
    ASSERT_EQ(v.values.size(), m.poles.size());
    for (std::size_t i = 0; i < v.values.size(); ++i) {
        EXPECT_LE(v.error[i], v.allowance(i));
        EXPECT_LE(std::abs(v.values[i] - m.poles[i]), 1e-9 * std::abs(m.poles[i])) << m.poles[i];
    }
}

// Loops the old solver put wrong (9 of 13 poles at 0: UNSTABLE) are stable.
TEST(ClosedLoopPoles, FilterPolesNoLongerMakeZeroPoles) {
    for (const std::string& law : {thrust_law + "/(1 + s/1e5)", thrust_law + "*(1 + s/500)/(1 + s/600)",
                                   std::string("transfer_function: (0.8 + 1/s + 0.00096*s/(1 + s/8000))/(1 + s/1e5)")}) {
        SCOPED_TRACE(law);
        const auto c = compile_text(with(thrust7500, thrust_law, law), "filtered");
        const auto& a = *c.electrical->closed_loop;
        for (const auto* m : {&a.band_limited, &*a.sampled}) {
            EXPECT_TRUE(m->stable) << m->statement;
            for (const auto& p : m->poles) {
                EXPECT_TRUE(std::isfinite(p.real()) && std::isfinite(p.imag())) << p;
                EXPECT_LT(p.real(), 0.0) << p;
            }
        }
        EXPECT_TRUE(c.warnings.empty());
    }
}

// sample_rate 1e12: the sampled loop is the continuous one (sampled UNSTABLE before).
TEST(ClosedLoopPoles, AFastSampledLoopIsTheContinuousLoop) {
    const auto c = compile_text(with(thrust7500, "sample_rate: 20000", "sample_rate: 1e12"), "fast");
    const auto& a = *c.electrical->closed_loop;
    ASSERT_TRUE(a.sampled);
    EXPECT_TRUE(a.band_limited.stable);
    EXPECT_TRUE(a.sampled->stable) << a.sampled->statement;
    ASSERT_EQ(a.sampled->poles.size(), a.band_limited.poles.size());
    // At T = 1e-12 s the zero-order hold and Tustin differ from the continuous
    // loop by O((p T)^2) relative: 1e-14 for the fastest pole.
    EXPECT_LE(worst_relative_difference(a.sampled->poles, a.band_limited.poles), 1e-6);
    for (const auto& z : a.sampled->z_poles) EXPECT_LT(std::abs(z), 1.0);
}

// What cannot be solved to the stated accuracy is a positioned error saying why.
TEST(ClosedLoopPoles, WhatCannotBeSolvedIsAPositionedError) {
    // A 50-fold root in z: its double coefficients fix the roots only to ~0.5 (all 59 z-poles were 0, "stable").
    EXPECT_EQ(first_error(with(thrust7500, thrust_law, "discrete: 8*(z - 0.99)^50/(z - 0.5)^50"), "disc50"),
              "disc50.yaml:54:3: error: the controller's denominator cannot be represented in double precision: evaluated "
              "from its rounded coefficients at z = exp(0.000125j) it loses a factor 7.9e+18 of accuracy (more than 1e-08 "
              "of its value), as a root repeated many times makes it; write the law with fewer repeated factors");
    // A double pole is an ordinary filter, and its law is exact in double precision.
    EXPECT_EQ(first_error(with(thrust7500, thrust_law, thrust_law + "/(1 + s/2e4)^2"), "double_pole"), "(compiled)");
    // kp 1e300: UNSTABLE with 11 poles at 0 before.
    const std::string kp = first_error(
        with(thrust7500, thrust_law, "pid: {kp: 1e300, ki: 1, kd: 0.00096, derivative_cutoff: 2000}"), "kp");
    EXPECT_EQ(kp.rfind("kp.yaml:53:1: error: the closed loop (K_x G_x(s), continuous) has a pole at ", 0), 0u) << kp;
    EXPECT_NE(kp.find("whether the loop is stable cannot be decided in double precision"), std::string::npos) << kp;
    // sample_rate 1e-3 and inertia 1e-300: "fails its independent check" before, which no valid spec may produce.
    const std::string slow = first_error(with(thrust7500, "sample_rate: 20000", "sample_rate: 1e-3"), "slow");
    EXPECT_EQ(slow.rfind("slow.yaml:35:3: error: 'sample_rate' 0.001 Hz: the zero-order hold of the model over one sample "
                         "(T = 1000 s) cannot be computed to double precision (its unstable pole at +449.7 1/s grows by a "
                         "factor 10^1.95e+05 in one sample): ",
                         0),
              0u)
        << slow;
    const std::string light = first_error(with(thrust7500, "inertia: [34]", "inertia: [1e-300]"), "light");
    EXPECT_EQ(light.rfind("light.yaml:48:3: error: the rotor's mass or inertia puts the plant's poles at up to 4.59e+145 1/s "
                          "(the actuator's reach 1.09e+04 1/s), and the plant model cannot be computed to double precision: ",
                          0),
              0u)
        << light;
    for (const auto* text : {&slow, &light}) EXPECT_EQ(text->find("independent check"), std::string::npos) << *text;
}

// A stable or unstable verdict holds wherever it is given: no pole is non-finite.
TEST(ClosedLoopPoles, NoVerdictWithANonFinitePole) {
    for (const auto& c : cases()) {
        const auto compiled = compile_text(c.text, c.name);
        const auto& a = *compiled.electrical->closed_loop;
        for (const auto* m : {&a.band_limited, &a.static_stiffness, a.sampled ? &*a.sampled : nullptr}) {
            if (m == nullptr) continue;
            for (std::size_t i = 0; i < m->poles.size(); ++i) {
                EXPECT_TRUE(std::isfinite(m->poles[i].real()) && std::isfinite(m->poles[i].imag())) << c.name;
                EXPECT_TRUE(std::isfinite(m->damping[i])) << c.name;
            }
        }
    }
}

// ---- warnings --------------------------------------------------------------

// The paper's loop without the back-EMF's bandwidth limit is unstable, and so is
// the thrust loop at a tenth of its sensor gain: compile and check warn at the
// controller (before, only `report` said UNSTABLE).
TEST(ClosedLoopWarnings, AnUnstableLoopWarnsAtTheController) {
    const std::string weak = with(thrust, "gain: 15000   # V/m", "gain: 1500");
    const auto c = compile_text(weak, "weak");
    ASSERT_FALSE(c.electrical->closed_loop->band_limited.stable);
    ASSERT_EQ(c.warnings.size(), 2u);  // the model as derived, and the loop sampled as firmware runs it
    EXPECT_TRUE(c.warnings[0].warning);
    EXPECT_EQ(c.warnings[0].str().rfind("weak.yaml:53:1: warning: the closed loop (K_x G_x(s), continuous) is UNSTABLE: ", 0), 0u)
        << c.warnings[0].str();
    EXPECT_EQ(c.warnings[1].str().rfind("weak.yaml:53:1: warning: the closed loop (K_x G_x(s), sampled at 20000 Hz) is UNSTABLE: ", 0),
              0u)
        << c.warnings[1].str();
    std::vector<ambc::Diagnostic> checked;
    (void)ambc::check_actuator(ambc::spec::read_spec_text(weak, "weak.yaml"), nullptr, &checked);
    ASSERT_EQ(checked.size(), 2u);
    EXPECT_EQ(checked[0].str(), c.warnings[0].str());
    // The paper's own spec: its static-K_x model is unstable by design (the
    // paper's point), and that comparison is no warning.
    const auto paper = compile_text(thrust, "thrust");
    EXPECT_FALSE(paper.electrical->closed_loop->static_stiffness.stable);
    EXPECT_TRUE(paper.warnings.empty());
}

// ---- exact zeros -----------------------------------------------------------

// Issue 24's spec m3: the cross stiffness of a symmetric ring of series
// horseshoes is exactly 0; it was ~1e-33 with digits that changed every run.
TEST(ExactZeros, TheCrossStiffnessOfASymmetricRingIsZero) {
    const std::string m3 =
        "name: m3\n"
        "parameters: {g0: 0.5e-3, w: 20e-3, l: 30e-3, A: w*l, N: 180, Bsat: 1.2, Ib: g0*Bsat/(2*mu0*N), R0: 0.1, "
        "Kp_amp: 6000, Ki_amp: 60000, ga: 1}\n"
        "dofs: [x, y]\n"
        "poles:\n"
        "  - ring: {count: 8, first_angle: 22.5*deg, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}\n"
        "coils:\n"
        "  sets: [[1, -2], [3, -4], [5, -6], [7, -8]]\n"
        "  resistance: 0.5\n"
        "amplifier: {voltage_gain: ga*R0*(Kp_amp*s + Ki_amp)/s, current_gain: (Kp_amp*s + Ki_amp)/s, sense_resistance: R0, "
        "bus_voltage: 150, sample_rate: 10000}\n"
        "operating_point: {currents: [Ib, Ib, Ib, Ib]}\n"
        "plant: {inertia: [15, 15]}\n";
    const auto c = compile_text(m3, "m3");
    const auto& Kx = c.electrical->numbers.Kx;
    EXPECT_EQ(Kx(0, 1), 0.0);
    EXPECT_EQ(Kx(1, 0), 0.0);
    EXPECT_FALSE(std::signbit(Kx(0, 1)));
    EXPECT_NEAR(Kx(0, 0), -1375098.7083139757, 1e-9 * 1375098.7);
    EXPECT_EQ(Kx(0, 0), Kx(1, 1));
}

}  // namespace
