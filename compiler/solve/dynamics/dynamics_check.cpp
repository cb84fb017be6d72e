#include "solve/dynamics/dynamics_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "solve/dynamics/eigenvalues.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

namespace {

using cd = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double two_pi = 6.283185307179586476925286766559;

// Largest entry of |a − b| against the larger of the two, "" when within tolerance.
std::string compare(const MatrixXd& computed, const MatrixXd& reference, double tolerance, const std::string& what) {
    if (computed.rows() != reference.rows() || computed.cols() != reference.cols())
        return fmt::format("{} has shape {}x{}, expected {}x{}", what, computed.rows(), computed.cols(), reference.rows(),
                           reference.cols());
    if (computed.size() == 0) return "";
    if (!computed.allFinite()) return what + " has an entry that is not finite";
    const double scale = std::max(computed.cwiseAbs().maxCoeff(), reference.cwiseAbs().maxCoeff());
    const double error = (computed - reference).cwiseAbs().maxCoeff();
    if (error <= tolerance * scale) return "";
    return fmt::format("{} differs from its independent value by {:.3g} relative", what, error / scale);
}

// The magnetic circuit of eq 4 solved numerically at one (q, I_s): the
// loop-law rows R_a φ_a − R_b φ_b = N_a I_a − N_b I_b and Σ φ = 0 per circuit,
// with each pole's path reluctance R_j = g/(μ0 A_eff(g)) + l/(μ0 μ_r A_fe)
// and slot leakage written out here in doubles, apart from model/pole_path.
class LoopLawModel {
public:
    LoopLawModel(const model::MagneticModel& model, const model::ElectricalModel& electrical)
        : model_(model), C_(to_double(electrical.C, {})) {
        const auto n = static_cast<Index>(model.pole_count);
        const auto& a = model.actuator;
        area_.resize(n);
        turns_.resize(n);
        iron_.setZero(n);
        edge_permeance_.setZero(n);
        edge_offset_.setOnes(n);
        for (Index j = 0; j < n; ++j) {
            const auto uj = static_cast<std::size_t>(j);
            area_(j) = to_double(a.poles[uj].area);
            turns_(j) = to_double(a.poles[uj].turns);
            if (a.iron.permeability)
                iron_(j) = to_double(a.iron.path_lengths[uj]) /
                           (mu0_ * to_double(*a.iron.permeability) * to_double(a.iron.path_areas[uj]));
            if (a.fringing) {
                const auto& f = *a.fringing;
                const double edges =
                    2 * to_double(f.lengths[uj]) + (f.stack_ends ? 2 * to_double(f.widths[uj]) : 0.0);
                edge_permeance_(j) = to_double(f.factor) * 2 * edges / M_PI;
                edge_offset_(j) = M_PI * to_double(f.reaches[uj]) / 2;
            }
        }
        if (a.leakage) leakage_ = to_double(a.leakage->permeance);
    }

    struct State {
        VectorXd linkage;  // per circuit
        VectorXd force;    // per dof
    };

    [[nodiscard]] State at(const VectorXd& q, const VectorXd& circuit_currents) const {
        const auto n = static_cast<Index>(model_.pole_count);
        const auto p = static_cast<Index>(model_.dof_count);
        GiNaC::exmap point;
        for (Index k = 0; k < p; ++k) point[model_.position[static_cast<std::size_t>(k)]] = GiNaC::numeric(q(k));
        VectorXd g(n);
        MatrixXd dg(p, n);
        for (Index j = 0; j < n; ++j) {
            g(j) = to_double(model_.gaps[static_cast<std::size_t>(j)].subs(point));
            for (Index k = 0; k < p; ++k)
                dg(k, j) = to_double(model_.gap_gradient[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)].subs(point));
        }
        const VectorXd I = C_ * circuit_currents;
        VectorXd phi = VectorXd::Zero(n);
        for (const auto& circuit : model_.actuator.circuits) {
            const auto size = static_cast<Index>(circuit.poles.size());
            MatrixXd R = MatrixXd::Zero(size, size);
            VectorXd rhs = VectorXd::Zero(size);
            for (Index t = 0; t + 1 < size; ++t) {
                const int a = circuit.poles[static_cast<std::size_t>(t)], b = circuit.poles[static_cast<std::size_t>(t + 1)];
                R(t, t) = reluctance(a, g(a));
                R(t, t + 1) = -reluctance(b, g(b));
                rhs(t) = turns_(a) * I(a) - turns_(b) * I(b);
            }
            R.row(size - 1).setOnes();
            const VectorXd local = R.partialPivLu().solve(rhs);
            for (Index t = 0; t < size; ++t) phi(circuit.poles[static_cast<std::size_t>(t)]) = local(t);
        }
        // F = -Σ_j φ_j²/2 ∂R_j/∂q at constant flux: only the gap's part moves.
        VectorXd half_squared_slope(n);
        for (Index j = 0; j < n; ++j) half_squared_slope(j) = phi(j) * phi(j) / 2 * gap_reluctance_slope(j, g(j));
        VectorXd coil_flux = phi;
        if (leakage_ != 0.0)
            for (const auto& circuit : model_.actuator.circuits) {
                const auto& poles = circuit.poles;
                const auto size = poles.size();
                for (std::size_t t = 0; t < (size > 2 ? size : size - 1); ++t) {
                    const int a = poles[t], b = poles[(t + 1) % size];
                    const double leak = leakage_ * (turns_(a) * I(a) - turns_(b) * I(b));
                    coil_flux(a) += leak;
                    coil_flux(b) -= leak;
                }
            }
        State s;
        s.force = -(dg * half_squared_slope);
        s.linkage = C_.transpose() * turns_.cwiseProduct(coil_flux);
        return s;
    }

private:
    // P/μ0 = A/g + c ln(1 + a/g), c = 2 k e/π, a = π r/2 (c = 0: no fringing).
    [[nodiscard]] double gap_permeance(Index j, double g) const {
        return area_(j) / g + edge_permeance_(j) * std::log1p(edge_offset_(j) / g);
    }
    [[nodiscard]] double reluctance(Index j, double g) const { return 1 / (mu0_ * gap_permeance(j, g)) + iron_(j); }
    // d/dg of 1/(μ0 P) = −P'/(μ0 P²), P' = −A/g² − c a/(g (g + a))
    [[nodiscard]] double gap_reluctance_slope(Index j, double g) const {
        const double P = gap_permeance(j, g);
        const double slope = -area_(j) / (g * g) - edge_permeance_(j) * edge_offset_(j) / (g * (g + edge_offset_(j)));
        return -slope / (mu0_ * P * P);
    }

    const model::MagneticModel& model_;
    MatrixXd C_;
    VectorXd area_, turns_;
    VectorXd iron_;                        // l/(μ0 μ_r A_fe) per pole [1/H]
    VectorXd edge_permeance_, edge_offset_;  // c = 2 k e/π [m], a = π r/2 [m] per pole
    double leakage_ = 0.0;                 // slot permeance [H]
    double mu0_ = to_double(4 * GiNaC::Pi / GiNaC::numeric(10000000));
};

// L, E, K_i, K_x by central differences of the loop-law model. λ is linear and
// F quadratic in the currents, so the current differences are exact up to
// round-off; position steps move the nearest gap by 1e-5 of itself.
std::string check_linearisation(const model::MagneticModel& model, const ElectricalStage& stage) {
    const auto& e = stage.numbers;
    const LoopLawModel eq4(model, stage.model);
    const auto ms = e.L.rows();
    const auto p = static_cast<Index>(model.dof_count);
    VectorXd q0(p);
    for (Index k = 0; k < p; ++k) q0(k) = to_double(model.nominal.at(model.position[static_cast<std::size_t>(k)]));
    const VectorXd i0 = e.bias;

    MatrixXd L(ms, ms), Ki(p, ms), E(ms, p), Kx(p, p);
    const double hi = std::max(1.0, i0.size() ? i0.cwiseAbs().maxCoeff() : 0.0);
    for (Index c = 0; c < ms; ++c) {
        VectorXd up = i0, down = i0;
        up(c) += hi;
        down(c) -= hi;
        const auto a = eq4.at(q0, up), b = eq4.at(q0, down);
        L.col(c) = (a.linkage - b.linkage) / (2 * hi);
        Ki.col(c) = (a.force - b.force) / (2 * hi);
    }
    for (Index l = 0; l < p; ++l) {
        double reach = 0.0, nearest = std::numeric_limits<double>::infinity();  // largest |dg/dq_l|, smallest gap
        for (std::size_t j = 0; j < model.pole_count; ++j) {
            reach = std::max(reach, std::abs(to_double(model.gap_gradient[static_cast<std::size_t>(l)][j].subs(model.nominal))));
            nearest = std::min(nearest, to_double(model.gaps[j].subs(model.nominal)));
        }
        const double h = reach > 0.0 ? 1e-5 * nearest / reach : 1e-9;
        VectorXd up = q0, down = q0;
        up(l) += h;
        down(l) -= h;
        const auto a = eq4.at(up, i0), b = eq4.at(down, i0);
        E.col(l) = (a.linkage - b.linkage) / (2 * h);
        Kx.col(l) = -(a.force - b.force) / (2 * h);
    }
    for (const auto& problem : {compare(e.L, L, 1e-8, "the inductance matrix L"), compare(e.Ki, Ki, 1e-8, "K_i"),
                                compare(e.E, E, 1e-6, "the back-EMF matrix E"), compare(e.Kx, Kx, 1e-6, "K_x")})
        if (!problem.empty()) return problem + " (central differences of eq 4-5 and 13 at the operating point)";
    return "";
}

// Partial pivoting: full pivoting's rank threshold would treat the resolvent
// of a stiff model (eddy-lag poles over many decades) as singular and solve
// it wrongly.
MatrixXcd response(const StateSpace& m, cd s) {
    const auto n = m.A.rows();
    if (n == 0) return m.D.cast<cd>();
    const MatrixXcd resolvent = s * MatrixXcd::Identity(n, n) - m.A.cast<cd>();
    return m.C.cast<cd>() * resolvent.partialPivLu().solve(m.B.cast<cd>()) + m.D.cast<cd>();
}

// The tolerance of a response at s: 1e-6, or what round-off alone gives there
// when more. Both sides solve with the resolvent sI − A, whose condition number
// κ multiplies round-off: an eddy lag fitted over six decades puts poles from
// 1e-4 to 4.5e8 1/s in one model, κ ≈ 1e12 at the lowest frequencies checked,
// where two correct computations differ by 1e-5.
double response_tolerance(const StateSpace& m, cd s) {
    const auto n = m.A.rows();
    if (n == 0) return 1e-6;
    const MatrixXcd resolvent = s * MatrixXcd::Identity(n, n) - m.A.cast<cd>();
    const double rcond = resolvent.partialPivLu().rcond();
    return std::max(1e-6, 1e3 * std::numeric_limits<double>::epsilon() / std::max(rcond, 1e-300));
}

// Frequencies [rad/s] spanning the model's poles, two decades beyond each end.
std::vector<double> frequencies(const std::vector<cd>& model_poles) {
    double low = std::numeric_limits<double>::infinity(), high = 0.0;
    for (const auto& pole : model_poles) {
        const double w = std::abs(pole);
        if (w <= 0.0) continue;
        low = std::min(low, w);
        high = std::max(high, w);
    }
    if (high == 0.0) low = high = 1e3;
    low = std::max(low / 100, 1e-3);
    high = std::min(high * 100, 1e10);
    std::vector<double> result;
    constexpr int points = 13;
    // An irrational offset of the grid keeps it off any pole that sits on a round frequency.
    for (int i = 0; i < points; ++i) result.push_back(low * std::pow(high / low, (i + 0.37) / points));
    return result;
}

// Each column of `computed` against `direct`, the outputs split into blocks of
// one unit (forces, currents, positions) so that a small one is not hidden by a large one.
std::string compare_response(const MatrixXcd& computed, const MatrixXcd& direct, const std::vector<Index>& block_rows,
                             const std::vector<std::string>& inputs, const std::vector<std::string>& outputs, double w,
                             const std::string& model_name, double tolerance) {
    Index first = 0;
    for (Index rows : block_rows) {
        double block_scale = 0.0;
        for (Index c = 0; c < direct.cols(); ++c) block_scale = std::max(block_scale, direct.block(first, c, rows, 1).norm());
        for (Index c = 0; c < direct.cols(); ++c) {
            const double reference = direct.block(first, c, rows, 1).norm();
            const double error = (computed.block(first, c, rows, 1) - direct.block(first, c, rows, 1)).norm();
            if (!(error <= tolerance * std::max(reference, 1e-9 * block_scale))) {  // NaN fails too
                Index worst = 0;
                const Eigen::VectorXcd difference = computed.block(first, c, rows, 1) - direct.block(first, c, rows, 1);
                difference.cwiseAbs().maxCoeff(&worst);
                return fmt::format("the {} state space's response from {} to {} at {:.6g} Hz differs from the coil "
                                   "equations solved directly by {:.3g} relative",
                                   model_name, inputs[static_cast<std::size_t>(c)],
                                   outputs[static_cast<std::size_t>(first + worst)], w / two_pi,
                                   error / std::max(reference, 1e-300));
            }
        }
        first += rows;
    }
    return "";
}

// `in_plant` (may be null) is set when the failure is the plant's (the actuator's response agreed).
std::string check_frequency_responses(const model::MagneticModel& model, const ElectricalStage& stage, bool* in_plant = nullptr) {
    const auto& e = stage.numbers;
    const auto& d = stage.dynamics;
    const auto m = e.L.rows();
    const auto p = static_cast<Index>(model.dof_count);
    const MatrixXcd I_m = MatrixXcd::Identity(m, m);
    for (double w : frequencies(d.actuator_poles)) {
        const cd s(0.0, w);
        const cd ge = d.eddy ? d.eddy->lag(s) : cd(1.0);
        const cd gv = d.voltage_gain(s), gi = d.current_gain(s);
        const MatrixXcd M = s * ge * e.L.cast<cd>() + e.R.cast<cd>() + d.sense_resistance * gi * I_m;
        const auto lu = M.partialPivLu();
        MatrixXcd direct = MatrixXcd::Zero(p + m, m + 2 * p);
        const MatrixXcd from_vref = lu.solve(gv * I_m);
        const MatrixXcd from_velocity = lu.solve(-ge * e.E.cast<cd>());
        direct.block(p, 0, m, m) = from_vref;
        direct.block(0, 0, p, m) = ge * e.Ki.cast<cd>() * from_vref;
        direct.block(0, m, p, p) = -ge * e.Kx.cast<cd>();
        direct.block(p, m + p, m, p) = from_velocity;
        direct.block(0, m + p, p, p) = ge * e.Ki.cast<cd>() * from_velocity;
        const MatrixXcd actuator = response(d.actuator, s);
        if (auto problem = compare_response(actuator, direct, {p, m}, d.actuator.inputs, d.actuator.outputs, w, "actuator",
                                            response_tolerance(d.actuator, s));
            !problem.empty())
            return problem + " (eq 35-37)";

        if (!d.plant) continue;
        // Rotor: M s² q = F + F_ext, F = F_V V_ref + (F_q + s F_v) q, from the verified actuator response.
        const auto& el = *model.actuator.electrical;
        VectorXd inertia(p);
        for (Index k = 0; k < p; ++k) inertia(k) = to_double(el.plant->inertia[static_cast<std::size_t>(k)]);
        const MatrixXcd fq = actuator.block(0, m, p, p) + s * actuator.block(0, m + p, p, p);
        const MatrixXcd iq = actuator.block(p, m, m, p) + s * actuator.block(p, m + p, m, p);
        const MatrixXcd motion = (s * s * inertia.cast<cd>().asDiagonal().toDenseMatrix() - fq).partialPivLu().solve(
            [&] {
                MatrixXcd drive(p, m + p);
                drive << actuator.block(0, 0, p, m), MatrixXcd::Identity(p, p);
                return drive;
            }());
        MatrixXcd closed(p + m + p, m + p);
        closed.topRows(p) = motion;
        closed.middleRows(p, m) = iq * motion;
        closed.middleRows(p, m).leftCols(m) += actuator.block(p, 0, m, m);
        closed.bottomRows(p) = fq * motion;
        closed.bottomRows(p).leftCols(m) += actuator.block(0, 0, p, m);
        if (auto problem = compare_response(response(*d.plant, s), closed, {p, m, p}, d.plant->inputs, d.plant->outputs, w,
                                            "plant", response_tolerance(*d.plant, s));
            !problem.empty()) {
            if (in_plant) *in_plant = true;
            return problem + " (the actuator closed with the rotor, M s^2 q = F + F_ext)";
        }
    }
    return "";
}

// exp([A B; 0 0] T) by a Taylor series on a matrix scaled to norm ≤ 1/4, then squared back.
MatrixXd taylor_exponential(const MatrixXd& X) {
    const double norm = X.size() ? X.cwiseAbs().colwise().sum().maxCoeff() : 0.0;
    int squarings = 0;
    while (norm / std::ldexp(1.0, squarings) > 0.25) ++squarings;
    const MatrixXd scaled = X / std::ldexp(1.0, squarings);
    MatrixXd sum = MatrixXd::Identity(X.rows(), X.cols()), term = sum;
    for (int k = 1; k <= 30; ++k) {
        term = (term * scaled / k).eval();
        sum += term;
        if (term.cwiseAbs().maxCoeff() <= 1e-18 * sum.cwiseAbs().maxCoeff()) break;
    }
    for (int i = 0; i < squarings; ++i) sum = (sum * sum).eval();
    return sum;
}

std::string check_discretisation(const StateSpace& c, const DiscreteStateSpace& d, const std::string& name) {
    const auto n = c.A.rows(), k = c.B.cols();
    MatrixXd augmented = MatrixXd::Zero(n + k, n + k);
    augmented.topLeftCorner(n, n) = c.A * d.sample_time;
    augmented.topRightCorner(n, k) = c.B * d.sample_time;
    const MatrixXd phi = taylor_exponential(augmented);
    // Squaring amplifies round-off with the norm of A T: the bound grows with it.
    const double norm = augmented.size() ? augmented.cwiseAbs().colwise().sum().maxCoeff() : 0.0;
    const double tolerance = 1e-10 * std::max(1.0, norm);
    for (const auto& problem : {compare(d.A, phi.topLeftCorner(n, n), tolerance, "the discrete " + name + " A"),
                                compare(d.B, phi.topRightCorner(n, k), tolerance, "the discrete " + name + " B")})
        if (!problem.empty()) return problem + " (zero-order hold, against a Taylor series of the matrix exponential)";
    if (d.C != c.C || d.D != c.D) return "the discrete " + name + " C, D are not the continuous ones";
    return "";
}

}  // namespace

std::string dynamics_check_failure(const model::MagneticModel& model, const ElectricalStage& stage) {
    if (auto problem = check_linearisation(model, stage); !problem.empty()) return problem;
    if (auto problem = check_frequency_responses(model, stage); !problem.empty()) return problem;
    const auto& d = stage.dynamics;
    if (d.actuator_discrete)
        if (auto problem = check_discretisation(d.actuator, *d.actuator_discrete, "actuator"); !problem.empty()) return problem;
    if (d.plant && d.plant_discrete)
        if (auto problem = check_discretisation(*d.plant, *d.plant_discrete, "plant"); !problem.empty()) return problem;
    return "";
}

namespace {

double largest_modulus(const std::vector<cd>& poles) {
    double r = 0.0;
    for (const auto& p : poles) r = std::max(r, std::abs(p));
    return r;
}

// The poles of a model as reported, or the reason they cannot be (empty when accurate).
std::string pole_accuracy_problem(const MatrixXd& A, const std::string& what) {
    const VerifiedEigenvalues v = verified_eigenvalues(A);
    if (!v.finite) return what + " has entries beyond double precision";
    if (v.accurate_or_zero()) return "";
    std::size_t w = 0;
    double worst = -1.0;
    for (std::size_t i = 0; i < v.values.size(); ++i)
        if (std::abs(v.values[i]) > v.error[i] && v.error[i] / v.allowance(i) > worst) {
            worst = v.error[i] / v.allowance(i);
            w = i;
        }
    return fmt::format("the poles of {} cannot be computed to {:g} of their modulus: near {} 1/s two eigensolvers on the "
                       "balanced matrix (LAPACK, double; Eigen, long double) differ by {:.2g}",
                       what, pole_relative_tolerance, complex_text(v.values[w]), v.error[w]);
}

}  // namespace

void verify_dynamics(const model::MagneticModel& model, const ElectricalStage& stage) {
    const auto& el = *model.actuator.electrical;
    const auto& d = stage.dynamics;
    auto internal = [&](const std::string& problem) {
        return SpecError(el.amplifier.where, "the dynamic model fails its independent check, so nothing is written: " + problem);
    };
    if (auto problem = check_linearisation(model, stage); !problem.empty()) throw internal(problem);
    if (auto problem = pole_accuracy_problem(d.actuator.A, "the actuator (amplifiers and coils)"); !problem.empty())
        throw internal(problem);
    // The rotor is the one thing the plant adds to the verified actuator: a
    // plant that cannot be computed is one whose mass or inertia puts its
    // dynamics beyond what double precision carries beside the actuator's.
    auto plant_error = [&](const std::string& problem) {
        return SpecError(el.plant->where,
                         fmt::format("the rotor's mass or inertia puts the plant's poles at up to {:.3g} 1/s (the actuator's "
                                     "reach {:.3g} 1/s), and the plant model cannot be computed to double precision: {}",
                                     largest_modulus(d.plant_poles), largest_modulus(d.actuator_poles), problem));
    };
    bool in_plant = false;
    if (auto problem = check_frequency_responses(model, stage, &in_plant); !problem.empty())
        throw in_plant ? plant_error(problem) : internal(problem);
    if (d.plant)
        if (auto problem = pole_accuracy_problem(d.plant->A, "the plant"); !problem.empty()) throw plant_error(problem);
    // A sample period the model cannot be held over in double precision: the
    // zero-order hold of an unstable plant grows by e^(p T) in one sample.
    auto sampling_error = [&](const std::string& problem) {
        const double T = d.actuator_discrete ? d.actuator_discrete->sample_time : 0.0;
        double fastest_growth = 0.0;
        for (const auto* poles : {&d.actuator_poles, &d.plant_poles})
            for (const auto& p : *poles) fastest_growth = std::max(fastest_growth, p.real());
        const std::string growth =
            fastest_growth > 0.0 ? fmt::format(" (its unstable pole at +{:.4g} 1/s grows by a factor 10^{:.3g} in one sample)",
                                               fastest_growth, fastest_growth * T / std::log(10.0))
                                 : std::string();
        return SpecError(el.amplifier.where,
                         fmt::format("'sample_rate' {:g} Hz: the zero-order hold of the model over one sample (T = {:g} s) "
                                     "cannot be computed to double precision{}: {}",
                                     1.0 / T, T, growth, problem));
    };
    if (d.actuator_discrete)
        if (auto problem = check_discretisation(d.actuator, *d.actuator_discrete, "actuator"); !problem.empty())
            throw sampling_error(problem);
    if (d.plant && d.plant_discrete)
        if (auto problem = check_discretisation(*d.plant, *d.plant_discrete, "plant"); !problem.empty())
            throw sampling_error(problem);
}

}  // namespace ambc::solve
