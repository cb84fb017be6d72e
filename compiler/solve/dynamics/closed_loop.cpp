#include "solve/dynamics/closed_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/magnetic_model.hpp"
#include "solve/dynamics/controller_realisation.hpp"
#include "solve/dynamics/dynamics.hpp"
#include "solve/dynamics/eigenvalues.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

namespace {

using cd = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double two_pi = 6.283185307179586476925286766559;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// ---- the loop --------------------------------------------------------------

// Everything round one loop, in one domain (continuous, or sampled at
// sample_time): the measured plant x' = Ag x + Bg V_ref + Bf F_ext, y = Cg x,
// q = Cq x; the controller x_c' = Ac x_c + Bc e, u = Cc x_c + Dc e; V_ref = T u.
struct LoopParts {
    MatrixXd Ag, Bg, Bf, Cg, Cq;
    MatrixXd Ac, Bc, Cc, Dc;
    MatrixXd T;
    bool discrete = false;
    double sample_time = 0.0;
    // Sampled: (Ag − I)/T and (Ac − I)/T, computed without cancellation (DiscreteStateSpace::delta).
    MatrixXd Ag_delta, Ac_delta;
};

// The loop's state matrix with a gain kappa_r on each command (all 1: the loop as built).
MatrixXd loop_matrix(const LoopParts& l, const VectorXd& kappa) {
    const MatrixXd Tk = l.T * kappa.asDiagonal();
    const Index ng = l.Ag.rows(), nc = l.Ac.rows();
    MatrixXd A(ng + nc, ng + nc);
    A.topLeftCorner(ng, ng) = l.Ag - l.Bg * Tk * l.Dc * l.Cg;
    if (nc > 0) {
        A.topRightCorner(ng, nc) = l.Bg * Tk * l.Cc;
        A.bottomLeftCorner(nc, ng) = -l.Bc * l.Cg;
        A.bottomRightCorner(nc, nc) = l.Ac;
    }
    return A;
}

// The matrix whose eigenvalues are the loop's poles: the state matrix of a
// continuous loop; of a sampled one (A_cl − I)/T, the delta operator's, so that
// a pole z = 1 + T μ keeps its distance from 1 at any sample rate.
MatrixXd spectral_matrix(const LoopParts& l, const VectorXd& kappa) {
    if (!l.discrete) return loop_matrix(l, kappa);
    const MatrixXd Tk = l.T * kappa.asDiagonal();
    const double h = l.sample_time;
    const Index ng = l.Ag.rows(), nc = l.Ac.rows();
    MatrixXd A(ng + nc, ng + nc);
    A.topLeftCorner(ng, ng) = l.Ag_delta - (l.Bg / h) * Tk * l.Dc * l.Cg;
    if (nc > 0) {
        A.topRightCorner(ng, nc) = (l.Bg / h) * Tk * l.Cc;
        A.bottomLeftCorner(nc, ng) = -(l.Bc / h) * l.Cg;
        A.bottomRightCorner(nc, nc) = l.Ac_delta;
    }
    return A;
}

// A sampled loop's spectral value as its pole in z: z = 1 + T μ.
cd z_of(cd mu, double T) { return 1.0 + T * mu; }

// ln(z)/T for z = 1 + w, w = T μ, without forming 1 + w: log1p of the
// modulus squared, |1 + w|² − 1 = 2 Re w + |w|².
// Far from z = 1 (|z|² < 1/2) there is nothing to cancel and z itself is used:
// log1p(−1 + 6e-19) would be −inf for the z ≈ −8e-10 of an eddy-lag pole at
// 4.5e8 1/s sampled at 20 kHz.
cd s_of_delta(cd mu, double T) {
    const cd w = T * mu;
    const double grow = 2.0 * w.real() + std::norm(w);
    if (grow < -0.5) return std::log(1.0 + w) / T;
    return cd(0.5 * std::log1p(grow), std::atan2(w.imag(), 1.0 + w.real())) / T;
}

// 1 − |z| of a sampled pole without cancellation (its distance inside the unit circle).
double inside_unit_circle(cd mu, double T) {
    const cd w = T * mu;
    const double grow = 2.0 * w.real() + std::norm(w);
    return -grow / (1.0 + std::abs(1.0 + w));
}

// The loop opened at command o (the others closed): input w = the command
// into the distribution, output the loop gain's return, so that the model's
// response is L_o (u_o = −L_o w).
StateSpace opened_at(const LoopParts& l, Index o) {
    VectorXd kappa = VectorXd::Ones(l.T.cols());
    kappa(o) = 0.0;
    const Index ng = l.Ag.rows(), nc = l.Ac.rows();
    StateSpace s;
    s.A = loop_matrix(l, kappa);
    s.B = MatrixXd::Zero(ng + nc, 1);
    s.B.topRows(ng) = l.Bg * l.T.col(o);
    s.C = MatrixXd::Zero(1, ng + nc);
    s.C.leftCols(ng) = l.Dc.row(o) * l.Cg;
    if (nc > 0) s.C.rightCols(nc) = -l.Cc.row(o);
    s.D = MatrixXd::Zero(1, 1);
    return s;
}

// Over the spectral matrix's eigenvalues (spectral_matrix): every one in the
// left half-plane, or inside the unit circle. No values (a matrix that is not
// finite, or a solver that failed) prove nothing: not stable.
bool is_stable(const std::vector<cd>& spectrum, const LoopParts& l, Index states) {
    if (static_cast<Index>(spectrum.size()) != states) return false;
    return std::all_of(spectrum.begin(), spectrum.end(), [&](cd v) {
        return l.discrete ? inside_unit_circle(v, l.sample_time) > 0.0 : v.real() < 0.0;
    });
}

cd frequency_point(const LoopParts& l, double w) {
    return l.discrete ? std::exp(cd(0.0, w * l.sample_time)) : cd(0.0, w);
}

cd siso_response(const StateSpace& s, cd at) {
    const Index n = s.A.rows();
    const Eigen::MatrixXcd resolvent = at * Eigen::MatrixXcd::Identity(n, n) - s.A.cast<cd>();
    const Eigen::VectorXcd x = resolvent.partialPivLu().solve(s.B.col(0).cast<cd>());
    return (s.C.row(0).cast<cd>() * x)(0) + s.D(0, 0);
}

// s-plane equivalent of a pole in z: ln(z)/T (for the open loop's poles, which only place the frequency grid).
cd s_plane(cd p, bool discrete, double T) { return discrete ? std::log(p) / T : p; }

// s-plane equivalent of a spectral value (see spectral_matrix).
cd s_of_spectral(cd v, const LoopParts& l) { return l.discrete ? s_of_delta(v, l.sample_time) : v; }

// The frequency at which an eigenvalue crosses the stability boundary [Hz] (spectral values).
double crossing_hz(const std::vector<cd>& p, const LoopParts& l) {
    if (p.empty()) return nan;
    cd worst = p.front();
    for (const auto& v : p)
        if (l.discrete ? inside_unit_circle(v, l.sample_time) < inside_unit_circle(worst, l.sample_time) : v.real() > worst.real())
            worst = v;
    return std::abs(s_of_spectral(worst, l).imag()) / two_pi;
}

// Frequencies [rad/s] covering the loop's dynamics: two decades beyond its
// slowest and fastest poles (a sampled loop stops short of Nyquist), 200 a decade.
// `closed` are s-plane poles, `open` the open loop's eigenvalues in its own domain.
std::vector<double> grid(const LoopParts& l, const std::vector<cd>& closed, const std::vector<cd>& open) {
    double low = std::numeric_limits<double>::infinity(), high = 0.0;
    for (const auto* set : {&closed, &open})
        for (const auto& p : *set) {
            const double w = std::abs(set == &open ? s_plane(p, l.discrete, l.sample_time) : p);
            if (!(w > 1e-9) || !std::isfinite(w)) continue;
            low = std::min(low, w);
            high = std::max(high, w);
        }
    if (!(high > 0.0)) low = high = 1e3;
    low = std::max(low / 100.0, two_pi * 1e-4);
    high = std::min(high * 100.0, two_pi * 1e8);
    if (l.discrete) high = std::min(high, 3.14159265358979323846 / l.sample_time * (1.0 - 1e-6));
    if (!(low < high)) low = high / 1000.0;
    const int points = std::max(50, static_cast<int>(std::ceil(200.0 * std::log10(high / low))));
    std::vector<double> w;
    for (int i = 0; i <= points; ++i) w.push_back(low * std::pow(high / low, static_cast<double>(i) / points));
    return w;
}

// Root of f on [a, b] (log scale), f(a) and f(b) of opposite signs.
template <typename F>
double bisect_log(F&& f, double a, double b) {
    double fa = f(a);
    for (int i = 0; i < 60; ++i) {
        const double m = std::sqrt(a * b);
        const double fm = f(m);
        if ((fm < 0) == (fa < 0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return std::sqrt(a * b);
}

struct Boundary {
    double gain = 0.0;
    double hz = nan;
};

// Gain margins at break o: walk a geometric ladder of gains (with the Nyquist
// crossings' own gains among its rungs) away from 1 until the loop is
// unstable, then bisect on the gain. Returns the boundary, or gain 0/inf.
Boundary stability_boundary(const LoopParts& l, Index o, const std::vector<double>& crossing_gains, bool upward) {
    const Index states = l.Ag.rows() + l.Ac.rows();
    auto poles_at = [&](double k) {
        VectorXd kappa = VectorXd::Ones(l.T.cols());
        kappa(o) = k;
        return balanced_eigenvalues(spectral_matrix(l, kappa));
    };
    std::vector<double> ladder;
    for (double k = 1.0; upward ? k <= 1e6 : k >= 1e-6; k = upward ? k * 1.15 : k / 1.15) ladder.push_back(k);
    for (double c : crossing_gains) {
        if (upward ? c > 1.0 : c < 1.0) {
            ladder.push_back(c * (1 + 1e-7));
            ladder.push_back(c * (1 - 1e-7));
        }
    }
    std::sort(ladder.begin(), ladder.end());
    if (!upward) std::reverse(ladder.begin(), ladder.end());
    double last_stable = 1.0;
    for (double k : ladder) {
        if (upward ? k <= 1.0 : k >= 1.0) continue;
        if (is_stable(poles_at(k), l, states)) {
            last_stable = k;
            continue;
        }
        double a = last_stable, b = k;  // stable at a, unstable at b
        for (int i = 0; i < 60; ++i) {
            const double m = std::sqrt(a * b);
            (is_stable(poles_at(m), l, states) ? a : b) = m;
        }
        const double boundary = std::sqrt(a * b);
        return {boundary, crossing_hz(poles_at(b), l)};
    }
    return {upward ? no_margin : 0.0, nan};
}

LoopBreak analyse_break(const LoopParts& l, Index o, const std::string& name, const std::vector<cd>& closed) {
    LoopBreak b;
    b.name = name;
    const StateSpace open = opened_at(l, o);
    const std::vector<double> w = grid(l, closed, poles(open.A));
    auto L = [&](double omega) { return siso_response(open, frequency_point(l, omega)); };
    std::vector<cd> values;
    values.reserve(w.size());
    for (double omega : w) values.push_back(L(omega));

    // Nyquist crossings of the negative real axis: a gain 1/|L| there moves a
    // pole onto the stability boundary.
    std::vector<double> crossing_gains;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        if ((values[i].imag() < 0) == (values[i + 1].imag() < 0)) continue;
        const double root = bisect_log([&](double omega) { return L(omega).imag(); }, w[i], w[i + 1]);
        const cd at = L(root);
        if (at.real() < 0 && std::isfinite(at.real())) crossing_gains.push_back(-1.0 / at.real());
    }
    const Boundary up = stability_boundary(l, o, crossing_gains, true);
    const Boundary down = stability_boundary(l, o, crossing_gains, false);
    b.gain_margin_upper = up.gain;
    b.gain_margin_upper_hz = up.hz;
    b.gain_margin_lower = down.gain;
    b.gain_margin_lower_hz = down.hz;

    // Phase margin: at each gain crossover, the distance of arg L from −180°.
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        const bool above = std::abs(values[i]) > 1.0, next_above = std::abs(values[i + 1]) > 1.0;
        if (above == next_above) continue;
        const double root = bisect_log([&](double omega) { return std::log(std::abs(L(omega))); }, w[i], w[i + 1]);
        double margin = std::arg(L(root)) * 360.0 / two_pi + 180.0;
        while (margin > 180.0) margin -= 360.0;
        while (margin <= -180.0) margin += 360.0;
        if (std::abs(margin) < std::abs(b.phase_margin_deg)) {
            b.phase_margin_deg = margin;
            b.phase_margin_hz = root / two_pi;
        }
    }

    // Sensitivity S = 1/(1 + L): its peak, refined by golden section round the grid's best point.
    auto sensitivity = [&](double omega) { return 1.0 / std::abs(1.0 + L(omega)); };
    std::size_t best = 0;
    for (std::size_t i = 0; i < w.size(); ++i)
        if (1.0 / std::abs(1.0 + values[i]) > 1.0 / std::abs(1.0 + values[best])) best = i;
    double a = std::log(w[best > 0 ? best - 1 : 0]), c = std::log(w[std::min(best + 1, w.size() - 1)]);
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int i = 0; i < 80 && c - a > 1e-12; ++i) {
        const double x1 = c - g * (c - a), x2 = a + g * (c - a);
        if (sensitivity(std::exp(x1)) > sensitivity(std::exp(x2)))
            c = x2;
        else
            a = x1;
    }
    const double refined = std::exp((a + c) / 2.0);
    const bool refined_better = sensitivity(refined) >= 1.0 / std::abs(1.0 + values[best]);
    b.sensitivity_peak = refined_better ? sensitivity(refined) : 1.0 / std::abs(1.0 + values[best]);
    b.sensitivity_peak_hz = (refined_better ? refined : w[best]) / two_pi;

    // The curves for plots: every tenth grid point (20 a decade) and the peak.
    std::vector<double> curve;
    for (std::size_t i = 0; i < w.size(); i += 10) curve.push_back(w[i]);
    curve.push_back(b.sensitivity_peak_hz * two_pi);
    std::sort(curve.begin(), curve.end());
    for (double omega : curve) {
        const cd at = L(omega);
        b.frequency_hz.push_back(omega / two_pi);
        b.loop_gain.push_back(at);
        b.sensitivity.push_back(1.0 / std::abs(1.0 + at));
    }
    return b;
}

std::string pole_text(cd p) { return complex_text(p, 4); }

ClosedLoopModel analyse(const LoopParts& l, const std::string& stiffness, const std::vector<std::string>& commands,
                        const SourceLocation& where) {
    ClosedLoopModel m;
    m.stiffness = stiffness;
    m.discrete = l.discrete;
    m.sample_time = l.sample_time;
    const std::string name = fmt::format("the closed loop ({}, {})", stiffness,
                                         l.discrete ? fmt::format("sampled at {:g} Hz", 1.0 / l.sample_time) : "continuous");
    const Index ng = l.Ag.rows(), nc = l.Ac.rows();
    const VectorXd ones = VectorXd::Ones(l.T.cols());
    m.closed.A = loop_matrix(l, ones);
    m.closed.B = MatrixXd::Zero(ng + nc, l.Bf.cols());
    m.closed.B.topRows(ng) = l.Bf;
    m.closed.C = MatrixXd::Zero(l.Cq.rows(), ng + nc);
    m.closed.C.leftCols(ng) = l.Cq;
    m.closed.D = MatrixXd::Zero(l.Cq.rows(), l.Bf.cols());

    // Every pole verified (solve/dynamics/eigenvalues.hpp), and a verdict only
    // where each pole's error is smaller than its distance from the boundary.
    const MatrixXd spectral = spectral_matrix(l, ones);
    const VerifiedEigenvalues v = verified_eigenvalues(spectral);
    if (!v.finite || !m.closed.A.allFinite())
        throw SpecError(where, fmt::format("{} has a state matrix with entries beyond double precision (largest finite gain "
                                           "of the loop: the controller, sensor and plant gains multiplied): its poles cannot "
                                           "be computed",
                                           name));
    const double T = l.sample_time;
    auto s_of = [&](cd value) { return s_of_spectral(value, l); };
    if (!v.accurate) {
        const std::size_t w = v.worst;
        const std::string near = l.discrete ? fmt::format("z = {}", complex_text(z_of(v.values[w], T), 6))
                                            : pole_text(v.values[w]) + " 1/s";
        throw SpecError(where, fmt::format("{} cannot be solved to the accuracy its poles are reported with ({:g} of their "
                                           "modulus): near {} two eigensolvers on the balanced state matrix (LAPACK in "
                                           "double, Eigen in long double) differ by {:.2g}, as they do at a repeated or "
                                           "tightly clustered pole",
                                           name, pole_relative_tolerance, near, l.discrete ? v.error[w] * T : v.error[w]));
    }
    std::vector<cd> s_poles;
    for (std::size_t i = 0; i < v.values.size(); ++i) {
        const cd value = v.values[i];
        const double margin = l.discrete ? inside_unit_circle(value, T) : -value.real();
        const double error = l.discrete ? v.error[i] * T : v.error[i];
        if (!(std::abs(margin) > error))
            throw SpecError(where, fmt::format("{} has a pole at {} 1/s{} whose distance from the stability boundary "
                                               "({:.3g}) is within its error ({:.3g}): whether the loop is stable cannot be "
                                               "decided in double precision",
                                               name, pole_text(s_of(value)),
                                               l.discrete ? fmt::format(" (z = {})", complex_text(z_of(value, T), 12)) : std::string(),
                                               std::abs(margin), error));
        const cd s = s_of(value);
        // A pole at z = 0 (to within its error) has no s-plane image, and the
        // report's poles are ln(z)/T: say so rather than print -inf.
        if (!std::isfinite(s.real()) || !std::isfinite(s.imag()) || (l.discrete && std::abs(z_of(value, T)) <= error))
            throw SpecError(where, fmt::format("{} has a pole at z = {} (within its error {:.2g} of 0), which has no "
                                               "s-plane equivalent ln(z)/T to report",
                                               name, complex_text(z_of(value, T), 6), error));
        if (l.discrete) m.z_poles.push_back(z_of(value, T));
        m.poles.push_back(s);
        const double magnitude = std::abs(s);
        m.damping.push_back(magnitude > 0 ? -s.real() / magnitude : nan);
        m.natural_frequency_hz.push_back(magnitude / two_pi);
    }
    m.stable = is_stable(v.values, l, ng + nc);
    if (m.stable) {
        std::size_t least = 0;
        for (std::size_t i = 0; i < m.poles.size(); ++i)
            if (m.damping[i] < m.damping[least] || (m.damping[i] == m.damping[least] && m.poles[i].imag() > m.poles[least].imag()))
                least = i;
        m.statement = fmt::format("stable: every closed-loop pole {} (least damped: {} 1/s, damping ratio {:.3g} at {:.4g} Hz)",
                                  l.discrete ? "inside the unit circle" : "in the left half-plane",
                                  pole_text(m.poles[least]), m.damping[least], m.natural_frequency_hz[least]);
        for (Index o = 0; o < l.T.cols(); ++o) {
            m.loops.push_back(analyse_break(l, o, commands[static_cast<std::size_t>(o)], m.poles));
            m.loops.back().iso_zone = iso_14839_3_zone(m.loops.back().sensitivity_peak);
        }
    } else {
        std::string list;
        int count = 0;
        for (std::size_t i = 0; i < v.values.size(); ++i) {
            const bool bad = l.discrete ? inside_unit_circle(v.values[i], T) <= 0.0 : v.values[i].real() >= 0.0;
            if (!bad) continue;
            ++count;
            if (m.poles[i].imag() < 0) continue;  // its conjugate is listed (ln z̄ = conj ln z for a sampled loop)
            list += (list.empty() ? "" : ", ") + pole_text(m.poles[i]) + (m.poles[i].imag() != 0.0 ? " (and conjugate)" : "");
        }
        m.statement = fmt::format("UNSTABLE: {} closed-loop pole{} {}: {} [1/s]", count, count == 1 ? "" : "s",
                                  l.discrete ? "on or outside the unit circle" : "in the closed right half-plane", list);
    }
    return m;
}

// The measured plant: the rotor plant's q outputs through the sensors.
struct MeasuredPlant {
    StateSpace g;  // inputs [V_ref (m); F_ext (p)], outputs y (p)
    MatrixXd Cq;   // q from the states
};

MeasuredPlant measure(const StateSpace& plant, Index m, Index p, const std::vector<double>& gain,
                      const std::vector<double>& bandwidth_hz) {
    const Index np = plant.A.rows();
    const MatrixXd Cq = plant.C.topRows(p);
    std::vector<Index> lagged;
    for (Index k = 0; k < p; ++k)
        if (std::isfinite(bandwidth_hz[static_cast<std::size_t>(k)])) lagged.push_back(k);
    const auto ns = static_cast<Index>(lagged.size());
    MeasuredPlant out;
    out.g.A = MatrixXd::Zero(np + ns, np + ns);
    out.g.A.topLeftCorner(np, np) = plant.A;
    out.g.B = MatrixXd::Zero(np + ns, m + p);
    out.g.B.topRows(np) = plant.B;
    out.g.C = MatrixXd::Zero(p, np + ns);
    out.g.D = MatrixXd::Zero(p, m + p);
    for (Index k = 0; k < p; ++k) out.g.C.block(k, 0, 1, np) = gain[static_cast<std::size_t>(k)] * Cq.row(k);
    for (Index i = 0; i < ns; ++i) {
        // y_k' = w (g q_k − y_k): a first-order lag of bandwidth w.
        const Index k = lagged[static_cast<std::size_t>(i)];
        const double w = two_pi * bandwidth_hz[static_cast<std::size_t>(k)];
        out.g.A.block(np + i, 0, 1, np) = w * gain[static_cast<std::size_t>(k)] * Cq.row(k);
        out.g.A(np + i, np + i) = -w;
        out.g.C.row(k).setZero();
        out.g.C(k, np + i) = 1.0;
    }
    out.Cq = MatrixXd::Zero(p, np + ns);
    out.Cq.leftCols(np) = Cq;
    return out;
}

// The loop's parts: the measured plant (continuous, or by zero-order hold at
// the controller's sample time) and the controller (continuous, or discrete).
LoopParts parts(const MeasuredPlant& plant, Index m, const StateSpace* continuous, const DiscreteStateSpace* discrete,
                const MatrixXd& T) {
    LoopParts l;
    if (discrete) {
        const DiscreteStateSpace d = discretise(plant.g, discrete->sample_time);
        l.Ag = d.A;
        l.Ag_delta = d.delta;
        l.Bg = d.B.leftCols(m);
        l.Bf = d.B.rightCols(d.B.cols() - m);
        l.discrete = true;
        l.sample_time = discrete->sample_time;
        l.Ac = discrete->A;
        l.Ac_delta = discrete->delta;
        l.Bc = discrete->B;
        l.Cc = discrete->C;
        l.Dc = discrete->D;
    } else {
        l.Ag = plant.g.A;
        l.Bg = plant.g.B.leftCols(m);
        l.Bf = plant.g.B.rightCols(plant.g.B.cols() - m);
        l.Ac = continuous->A;
        l.Bc = continuous->B;
        l.Cc = continuous->C;
        l.Dc = continuous->D;
    }
    l.Cg = plant.g.C;
    l.Cq = plant.Cq;
    l.T = T;
    return l;
}

}  // namespace

std::string iso_14839_3_zone(double peak) {
    if (peak < Iso14839Zones::a_b) return "A";
    if (peak < Iso14839Zones::b_c) return "B";
    if (peak < Iso14839Zones::c_d) return "C";
    return "D";
}

ClosedLoopAnalysis analyse_closed_loop(const model::MagneticModel& model, const ElectricalNumbers& numbers,
                                       const ActuatorDynamics& dynamics) {
    const auto& el = *model.actuator.electrical;
    const auto& c = *el.controller;
    const auto& sensor = *el.sensor;
    const auto m = numbers.L.rows();
    const auto p = static_cast<Index>(model.dof_count);
    ClosedLoopAnalysis a;

    for (std::size_t k = 0; k < static_cast<std::size_t>(p); ++k) {
        a.sensor_gain.push_back(to_double(sensor.gain[k]));
        a.sensor_bandwidth_hz.push_back(sensor.bandwidth_hz[k] ? to_double(*sensor.bandwidth_hz[k]) : nan);
    }
    const bool per_dof = c.form != "matrix";
    for (std::size_t r = 0; r < c.matrix.size(); ++r)
        a.commands.push_back(per_dof ? "u_" + model.actuator.dofs[r].name : "u" + std::to_string(r + 1));

    // V_ref = T u, in circuits (the coil sets that carry current).
    const auto commands = static_cast<Index>(c.matrix.size());
    if (!c.distribution.empty()) {
        a.distribution = MatrixXd::Zero(m, commands);
        for (Index circuit = 0; circuit < m; ++circuit) {
            const auto set = static_cast<std::size_t>(model.coils.alive_sets[static_cast<std::size_t>(circuit)]);
            for (Index k = 0; k < commands; ++k) a.distribution(circuit, k) = to_double(c.distribution[set][static_cast<std::size_t>(k)]);
        }
    } else {
        // Default: T = K_i⁺ (each command pushes its own dof and no other, at
        // DC with a static amplifier gain), each column scaled to a largest
        // entry of 1 so that a command is in volts at the most-driven amplifier.
        // For opposed magnets with equal bias this is (+1, −1).
        a.default_distribution = true;
        const Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(numbers.Ki);
        if (cod.rank() < p)
            throw SpecError(c.where, "the controller's default distribution (the pseudo-inverse of K_i) needs a K_i of full "
                                     "rank at the operating point, and this one has rank " +
                                         std::to_string(cod.rank()) + " for " + std::to_string(p) +
                                         " dofs: give 'distribution' (which amplifiers each command drives)");
        a.distribution = cod.pseudoInverse();
        for (Index k = 0; k < commands; ++k) {
            const double largest = a.distribution.col(k).cwiseAbs().maxCoeff();
            a.distribution.col(k) /= largest;
            // To 12 decimals: the pseudo-inverse's round-off would otherwise
            // print a symmetric pair as (1, −0.9999999999999999).
            for (Index r = 0; r < m; ++r) a.distribution(r, k) = std::round(a.distribution(r, k) * 1e12) / 1e12 + 0.0;
        }
    }

    // The controller, in its own domain and as firmware runs it.
    std::optional<double> T;
    if (el.amplifier.sample_rate) T = 1.0 / to_double(*el.amplifier.sample_rate);
    const StateSpace k = realise_controller(c);
    a.discrete_controller = c.domain == ir::ControllerDomain::discrete;
    // The law as the spec wrote it: a denominator whose double coefficients do
    // not fix its value (a root repeated many times) is another law, in the
    // loop and in firmware (solve/dynamics/controller_realisation.hpp).
    if (const DenominatorConditioning kappa = denominator_conditioning(c);
        kappa.worst * std::numeric_limits<double>::epsilon() > pole_relative_tolerance)
        throw SpecError(c.where, fmt::format("the controller's denominator{} cannot be represented in double precision: "
                                             "evaluated from its rounded coefficients at {} it loses a factor {:.2g} of accuracy "
                                             "(more than 1e-08 of its value), as a root repeated many times makes it; write "
                                             "the law with fewer repeated factors",
                                             c.matrix.size() > 1 ? fmt::format(" (row {})", kappa.row + 1) : std::string(),
                                             a.discrete_controller ? fmt::format("z = exp({:.3g}j)", kappa.frequency)
                                                                   : fmt::format("{:.4g} Hz", kappa.frequency / two_pi),
                                             kappa.worst));
    if (a.discrete_controller) {
        DiscreteStateSpace d{k.A, k.B, k.C, k.D, *T, (k.A - MatrixXd::Identity(k.A.rows(), k.A.cols())) / *T};
        a.controller_discrete = d;
    } else {
        a.controller = k;
        if (T) a.controller_discrete = tustin(k, *T);
    }

    // The two plants: as derived, and with the back-EMF removed.
    ElectricalNumbers without_back_emf = numbers;
    without_back_emf.E.setZero();
    const ActuatorDynamics static_dynamics = build_dynamics(model, without_back_emf);
    const MeasuredPlant band_limited = measure(*dynamics.plant, m, p, a.sensor_gain, a.sensor_bandwidth_hz);
    const MeasuredPlant static_plant = measure(*static_dynamics.plant, m, p, a.sensor_gain, a.sensor_bandwidth_hz);

    const SourceLocation& where = c.where;
    if (a.discrete_controller) {
        const auto& d = *a.controller_discrete;
        a.band_limited = analyse(parts(band_limited, m, nullptr, &d, a.distribution), "K_x G_x(s)", a.commands, where);
        a.static_stiffness = analyse(parts(static_plant, m, nullptr, &d, a.distribution), "static K_x", a.commands, where);
    } else {
        a.band_limited = analyse(parts(band_limited, m, &k, nullptr, a.distribution), "K_x G_x(s)", a.commands, where);
        a.static_stiffness = analyse(parts(static_plant, m, &k, nullptr, a.distribution), "static K_x", a.commands, where);
        if (T) {
            const auto& d = *a.controller_discrete;
            a.sampled = analyse(parts(band_limited, m, nullptr, &d, a.distribution), "K_x G_x(s)", a.commands, where);
        }
    }
    for (const ClosedLoopModel* loop : {&a.band_limited, a.sampled ? &*a.sampled : nullptr}) {
        if (loop == nullptr || loop->stable) continue;
        const std::string domain =
            loop->discrete ? fmt::format("sampled at {:g} Hz", 1.0 / loop->sample_time) : std::string("continuous");
        a.warnings.push_back({where, fmt::format("the closed loop ({}, {}) is {}", loop->stiffness, domain, loop->statement), true});
    }
    return a;
}

}  // namespace ambc::solve
