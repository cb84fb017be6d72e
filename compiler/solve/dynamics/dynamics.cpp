#include "solve/dynamics/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solve/dynamics/eigenvalues.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

namespace {

using cd = std::complex<double>;
constexpr double two_pi = 6.283185307179586476925286766559;

}  // namespace

cd EddyApproximation::sqrt_s(cd s) const {
    cd v = gain;
    for (std::size_t k = 0; k < zeros.size(); ++k) v *= (s + zeros[k]) / (s + poles[k]);
    return v;
}

EddyApproximation approximate_eddy_lag(double coefficient, double band_low_hz, double band_high_hz,
                                       std::optional<int> order, double tolerance) {
    const double wl = two_pi * band_low_hz, wh = two_pi * band_high_hz;
    // Oustaloup's recursive distribution, fitted over a band wider than the
    // requested one by `margin` on each side: the pairs missing beyond the fit
    // band cost phase roughly in proportion to fit_low/w inside it. Each order
    // takes the margin that serves it best.
    auto build_with = [&](int n, double margin) {
        const double fit_low = wl / margin, fit_high = wh * margin;
        EddyApproximation e;
        e.coefficient = coefficient;
        e.order = n;
        e.band_low_hz = band_low_hz;
        e.band_high_hz = band_high_hz;
        const double ratio = fit_high / fit_low;
        for (int k = 1; k <= n; ++k) {
            // Zero and pole at a quarter and three quarters of each of the n
            // equal log-segments: an average log-slope of 1/2.
            e.zeros.push_back(fit_low * std::pow(ratio, (k - 0.75) / n));
            e.poles.push_back(fit_low * std::pow(ratio, (k - 0.25) / n));
        }
        e.gain = 1.0;
        const double centre = std::sqrt(fit_low * fit_high);
        e.gain = std::sqrt(centre) / std::abs(e.sqrt_s(cd(0, centre)));
        double worst = 0;
        constexpr int points = 400;
        for (int i = 0; i < points; ++i) {
            const double w = wl * std::pow(wh / wl, static_cast<double>(i) / (points - 1));
            const cd s(0, w);
            const cd exact = 1.0 / (1.0 + coefficient * std::sqrt(s));
            worst = std::max(worst, std::abs(e.lag(s) - exact) / std::abs(exact));
        }
        e.max_relative_error = worst;
        return e;
    };
    auto build = [&](int n) {
        EddyApproximation best;
        for (double margin : {3.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 3000.0}) {
            auto e = build_with(n, margin);
            if (best.order == 0 || e.max_relative_error < best.max_relative_error) best = std::move(e);
        }
        return best;
    };
    if (order) return build(*order);
    constexpr int max_order = 40;
    for (int n = 1; n < max_order; ++n) {
        auto e = build(n);
        if (e.max_relative_error <= tolerance) return e;
    }
    return build(max_order);
}

namespace {

// L0 s + (1 + c' sqrt(s)) (R0 G_I + R), times G_I's denominator; and the
// numerators of G_a and G_x over the same denominator. With G_V and G_I over
// one denominator (the PI amplifier) it cancels, so s = 0 is no singularity.
struct SingleAxis {
    cd voltage, resistive, denominator;
};

SingleAxis single_axis(const ActuatorDynamics& d, double L0, double R, cd s, double c, const EddyApproximation* approx) {
    const cd root = approx ? approx->sqrt_s(s) : std::sqrt(s);
    const Rational gv = monic(d.voltage_gain), gi = monic(d.current_gain);
    const cd di = polynomial_at(gi.denominator, s);
    const cd resistive = d.sense_resistance * polynomial_at(gi.numerator, s) + R * di;
    const cd voltage = same_polynomial(gv.denominator, gi.denominator)
                           ? polynomial_at(gv.numerator, s)
                           : polynomial_at(gv.numerator, s) * di / polynomial_at(gv.denominator, s);
    return {voltage, resistive, L0 * s * di + (1.0 + c * root) * resistive};
}

}  // namespace

cd amplifier_transconductance(const ActuatorDynamics& d, double L0, double R, cd s, double c,
                              const EddyApproximation* approx) {
    const auto a = single_axis(d, L0, R, s, c, approx);
    return a.voltage / a.denominator;
}

cd stiffness_lag(const ActuatorDynamics& d, double L0, double R, cd s, double c, const EddyApproximation* approx) {
    const auto a = single_axis(d, L0, R, s, c, approx);
    return a.resistive / a.denominator;
}

ActuatorDynamics build_dynamics(const model::MagneticModel& model, const ElectricalNumbers& e) {
    const auto& el = *model.actuator.electrical;
    ActuatorDynamics d;
    d.voltage_gain = to_rational(el.amplifier.voltage_gain);
    d.current_gain = to_rational(el.amplifier.current_gain);
    d.sense_resistance = to_double(el.amplifier.sense_resistance);
    if (el.eddy_currents)
        d.eddy = approximate_eddy_lag(to_double(el.eddy_currents->coefficient), to_double(el.eddy_currents->band_low),
                                      to_double(el.eddy_currents->band_high), el.eddy_currents->order,
                                      to_double(el.eddy_currents->tolerance));

    const auto m = e.L.rows();
    const auto p = static_cast<Eigen::Index>(model.dof_count);
    const double R0 = d.sense_resistance;

    // One amplifier per circuit: V = G_V V_ref − G_I (R0 I), realised over a
    // common denominator so that a PI amplifier with G_V ∝ G_I has one state.
    Rational gv = monic(d.voltage_gain), gi = monic(d.current_gain);
    std::vector<double> denominator = gv.denominator;
    std::vector<double> nv = gv.numerator, ni = gi.numerator;
    if (!same_polynomial(gv.denominator, gi.denominator)) {
        denominator = polynomial_product(gv.denominator, gi.denominator);
        nv = polynomial_product(gv.numerator, gi.denominator);
        ni = polynomial_product(gi.numerator, gv.denominator);
    }
    for (auto& c : ni) c = -c;
    const MisoRealisation amp = realise_miso(denominator, {nv, ni});
    const auto na = amp.A.rows();
    const double dv = amp.D(0), di = -amp.D(1);  // V = C x + dv V_ref − di R0 I

    // Current coordinates: the circuit currents themselves when L is regular;
    // otherwise the modal currents of L's range as states and the null-space
    // modes as algebraic variables (zero inductance: V = R I there).
    const auto k0 = e.null_space.cols();
    d.algebraic_modes = static_cast<int>(k0);
    Eigen::MatrixXd Ur, U0 = e.null_space;
    if (k0 == 0) {
        Ur = Eigen::MatrixXd::Identity(m, m);
    } else {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(e.L);
        const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
        std::vector<Eigen::Index> keep;
        for (Eigen::Index i = 0; i < m; ++i)
            if (std::abs(eig.eigenvalues()(i)) > 1e-9 * largest) keep.push_back(i);
        Ur.resize(m, static_cast<Eigen::Index>(keep.size()));
        for (std::size_t i = 0; i < keep.size(); ++i) Ur.col(static_cast<Eigen::Index>(i)) = eig.eigenvectors().col(keep[i]);
    }
    const auto r = Ur.cols();
    const Eigen::MatrixXd Lr = Ur.transpose() * e.L * Ur;
    const Eigen::MatrixXd H = di * R0 * Eigen::MatrixXd::Identity(m, m) + e.R;

    // Eddy currents (eq 24): the flux, and with it the linkage and the force,
    // lag their static values by G_e = 1/(1 + c' ρ(s)), ρ ≈ sqrt(s). From
    // V − R I = s G_e (L I + E q):  L dI/dt + E dq/dt = κ u_e + c' C_ρ x_ρ with
    // u_e = V − R I, x_ρ the states of ρ driven by u_e, κ = 1 + c' D_ρ; and
    // F = G_e (Ki I − Kx q). For one axis this is exactly eq 25-27.
    MisoRealisation rho{Eigen::MatrixXd::Zero(0, 0), Eigen::MatrixXd::Zero(0, 1), Eigen::RowVectorXd::Zero(0),
             Eigen::RowVectorXd::Zero(1)};
    double cprime = 0.0;
    if (d.eddy) {
        cprime = d.eddy->coefficient;
        const auto n = static_cast<Eigen::Index>(d.eddy->zeros.size());
        // Cascade of (s + z_k)/(s + p_k) = 1 + (z_k − p_k)/(s + p_k), then the gain.
        rho.A = Eigen::MatrixXd::Zero(n, n);
        rho.B = Eigen::MatrixXd::Ones(n, 1);
        rho.C = Eigen::RowVectorXd::Zero(n);
        for (Eigen::Index k = 0; k < n; ++k) {
            const double residue = d.eddy->zeros[static_cast<std::size_t>(k)] - d.eddy->poles[static_cast<std::size_t>(k)];
            rho.A(k, k) = -d.eddy->poles[static_cast<std::size_t>(k)];
            for (Eigen::Index later = k + 1; later < n; ++later) rho.A(later, k) = residue;
            rho.C(k) = d.eddy->gain * residue;
        }
        rho.D(0) = d.eddy->gain;
    }
    const auto nr = rho.A.rows();
    const double kappa = 1.0 + cprime * rho.D(0);

    // State order: amplifiers, eddy lag of each circuit, eddy lag of each
    // force, current states.
    const auto off_rho = m * na, off_force = off_rho + m * nr, off_current = off_force + p * nr;
    const auto nx = off_current + r;
    const auto nu = m + 2 * p;
    const Eigen::MatrixXd Ca = block_diagonal(amp.C, m);
    const Eigen::MatrixXd Aa = block_diagonal(amp.A, m);
    const Eigen::MatrixXd Bv = block_diagonal(amp.B.col(0), m);
    const Eigen::MatrixXd Bi = block_diagonal(amp.B.col(1), m);  // multiplies R0 I (sign included)

    // u_e + H I = C x_a + dv V_ref, as maps of (X, u).
    Eigen::MatrixXd Px = Eigen::MatrixXd::Zero(m, nx), Pu = Eigen::MatrixXd::Zero(m, nu);
    Px.leftCols(m * na) = Ca;
    Pu.leftCols(m) = dv * Eigen::MatrixXd::Identity(m, m);
    // Drive S = κ (C x_a + dv V_ref) + c' C_ρ x_ρ − E dq/dt, so L dI/dt = S − κ H I.
    Eigen::MatrixXd Sx = kappa * Px, Su = kappa * Pu;
    if (nr > 0) Sx.middleCols(off_rho, m * nr) += cprime * block_diagonal(rho.C, m);
    Su.rightCols(p) -= e.E;
    const Eigen::MatrixXd Hk = kappa * H;
    Eigen::MatrixXd Zsel = Eigen::MatrixXd::Zero(r, nx);
    Zsel.rightCols(r) = Eigen::MatrixXd::Identity(r, r);

    Eigen::MatrixXd Ix = Ur * Zsel, Iu = Eigen::MatrixXd::Zero(m, nu);
    if (k0 > 0) {
        const Eigen::MatrixXd M = U0.transpose() * Hk * U0;
        Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
        if (!lu.isInvertible()) {
            // Name the coil sets the undetermined modes run through.
            std::string sets;
            for (Eigen::Index c = 0; c < m; ++c)
                if (U0.row(c).cwiseAbs().maxCoeff() > 1e-9)
                    sets += (sets.empty() ? "" : ", ") + std::to_string(model.coils.alive_sets[static_cast<std::size_t>(c)] + 1);
            throw SpecError(el.amplifier.current_gain.where,
                            "the amplifier's current feedback cancels the coil resistance (R + R0 G_I(inf) = 0) in a "
                            "current mode of coils " + sets +
                                " that has no inductance (eq 30): that mode's current is undetermined");
        }
        const Eigen::MatrixXd wx = lu.solve(U0.transpose() * (Sx - Hk * Ur * Zsel));
        const Eigen::MatrixXd wu = lu.solve(U0.transpose() * Su);
        Ix += U0 * wx;
        Iu += U0 * wu;
    }
    const Eigen::PartialPivLU<Eigen::MatrixXd> lr(Lr);
    const Eigen::MatrixXd zx = lr.solve(Ur.transpose() * (Sx - Hk * Ix));
    const Eigen::MatrixXd zu = lr.solve(Ur.transpose() * (Su - Hk * Iu));
    // dx_a/dt = A_a x_a + B_v V_ref + B_i (R0 I); B_i carries G_I's minus sign.
    Eigen::MatrixXd ax = R0 * Bi * Ix;
    ax.leftCols(m * na) += Aa;
    Eigen::MatrixXd au = R0 * Bi * Iu;
    au.leftCols(m) += Bv;
    // dx_ρ/dt = A_ρ x_ρ + B_ρ u_e
    const Eigen::MatrixXd Brho = block_diagonal(rho.B, m);
    Eigen::MatrixXd rx = Brho * (Px - H * Ix), ru = Brho * (Pu - H * Iu);
    if (nr > 0) rx.middleCols(off_rho, m * nr) += block_diagonal(rho.A, m);
    // Static force Ki I − Kx q, then its lag G_e = 1/(1 + c' ρ):
    // x' = (A_ρ − c' B_ρ C_ρ/κ) x + B_ρ/κ F_s,  F = −c' C_ρ/κ x + F_s/κ.
    Eigen::MatrixXd Fsx = e.Ki * Ix, Fsu = e.Ki * Iu;
    Fsu.middleCols(m, p) -= e.Kx;
    const Eigen::MatrixXd Ag = block_diagonal(rho.A - cprime / kappa * rho.B * rho.C, p);
    const Eigen::MatrixXd Bg = block_diagonal(rho.B / kappa, p);
    const Eigen::MatrixXd Cg = block_diagonal(-cprime / kappa * rho.C, p);
    Eigen::MatrixXd fx = Bg * Fsx, fu = Bg * Fsu;
    if (nr > 0) fx.middleCols(off_force, p * nr) += Ag;
    Eigen::MatrixXd Fx = Fsx / kappa, Fu = Fsu / kappa;
    if (nr > 0) Fx.middleCols(off_force, p * nr) += Cg;

    StateSpace& s = d.actuator;
    s.A.resize(nx, nx);
    s.A << ax, rx, fx, zx;
    s.B.resize(nx, nu);
    s.B << au, ru, fu, zu;
    s.C.resize(p + m, nx);
    s.C << Fx, Ix;
    s.D.resize(p + m, nu);
    s.D << Fu, Iu;
    for (auto* mat : {&s.A, &s.B, &s.C, &s.D}) zero_round_off(*mat);

    const auto& dofs = model.actuator.dofs;
    for (Eigen::Index c = 0; c < m; ++c)
        for (Eigen::Index i = 0; i < na; ++i)
            s.states.push_back("amplifier " + std::to_string(c + 1) + " state " + std::to_string(i + 1));
    for (Eigen::Index c = 0; c < m; ++c)
        for (Eigen::Index i = 0; i < nr; ++i)
            s.states.push_back("eddy lag circuit " + std::to_string(c + 1) + " state " + std::to_string(i + 1));
    for (const auto& dof : dofs)
        for (Eigen::Index i = 0; i < nr; ++i) s.states.push_back("eddy lag F_" + dof.name + " state " + std::to_string(i + 1));
    for (Eigen::Index i = 0; i < r; ++i)
        s.states.push_back(k0 == 0 ? "I" + std::to_string(i + 1) : "current mode " + std::to_string(i + 1));
    for (Eigen::Index c = 0; c < m; ++c) s.inputs.push_back("Vref" + std::to_string(c + 1));
    for (const auto& dof : dofs) s.inputs.push_back(dof.name);
    for (const auto& dof : dofs) s.inputs.push_back("d" + dof.name + "/dt");
    for (const auto& dof : dofs) s.outputs.push_back("F_" + dof.name);
    for (Eigen::Index c = 0; c < m; ++c) s.outputs.push_back("I" + std::to_string(c + 1));
    d.actuator_poles = verified_eigenvalues(s.A).values_zeroed();  // their accuracy: verify_dynamics

    if (el.plant) {
        Eigen::VectorXd inertia(p);
        for (Eigen::Index k = 0; k < p; ++k) inertia(k) = to_double(el.plant->inertia[static_cast<std::size_t>(k)]);
        const Eigen::MatrixXd Minv = inertia.cwiseInverse().asDiagonal();
        const auto nxp = nx + 2 * p, nup = m + p;
        StateSpace pl;
        pl.A = Eigen::MatrixXd::Zero(nxp, nxp);
        pl.B = Eigen::MatrixXd::Zero(nxp, nup);
        pl.A.topLeftCorner(nx, nx) = s.A;
        pl.A.block(0, nx, nx, p) = s.B.middleCols(m, p);
        pl.A.block(0, nx + p, nx, p) = s.B.rightCols(p);
        pl.B.topLeftCorner(nx, m) = s.B.leftCols(m);
        pl.A.block(nx, nx + p, p, p) = Eigen::MatrixXd::Identity(p, p);
        const Eigen::MatrixXd Fc = s.C.topRows(p), Fd = s.D.topRows(p);
        pl.A.block(nx + p, 0, p, nx) = Minv * Fc;
        pl.A.block(nx + p, nx, p, p) = Minv * Fd.middleCols(m, p);
        pl.A.block(nx + p, nx + p, p, p) = Minv * Fd.rightCols(p);
        pl.B.block(nx + p, 0, p, m) = Minv * Fd.leftCols(m);
        pl.B.block(nx + p, m, p, p) = Minv;
        pl.C = Eigen::MatrixXd::Zero(p + m + p, nxp);
        pl.D = Eigen::MatrixXd::Zero(p + m + p, nup);
        pl.C.block(0, nx, p, p) = Eigen::MatrixXd::Identity(p, p);
        for (int block = 0; block < 2; ++block) {  // I, then F: the actuator's outputs with q, dq/dt now states
            const Eigen::Index row = block == 0 ? p : p + m;
            const Eigen::Index from = block == 0 ? p : 0;
            const Eigen::Index rows = block == 0 ? m : p;
            pl.C.block(row, 0, rows, nx) = s.C.middleRows(from, rows);
            pl.C.block(row, nx, rows, p) = s.D.block(from, m, rows, p);
            pl.C.block(row, nx + p, rows, p) = s.D.block(from, m + p, rows, p);
            pl.D.block(row, 0, rows, m) = s.D.block(from, 0, rows, m);
        }
        for (auto* mat : {&pl.A, &pl.B, &pl.C, &pl.D}) zero_round_off(*mat);
        pl.states = s.states;
        for (const auto& dof : dofs) pl.states.push_back(dof.name);
        for (const auto& dof : dofs) pl.states.push_back("d" + dof.name + "/dt");
        for (Eigen::Index c = 0; c < m; ++c) pl.inputs.push_back("Vref" + std::to_string(c + 1));
        for (const auto& dof : dofs) pl.inputs.push_back("Fext_" + dof.name);
        for (const auto& dof : dofs) pl.outputs.push_back(dof.name);
        for (Eigen::Index c = 0; c < m; ++c) pl.outputs.push_back("I" + std::to_string(c + 1));
        for (const auto& dof : dofs) pl.outputs.push_back("F_" + dof.name);
        d.plant_poles = verified_eigenvalues(pl.A).values_zeroed();
        d.plant = std::move(pl);
    }

    if (el.amplifier.sample_rate) {
        const double T = 1.0 / to_double(*el.amplifier.sample_rate);
        d.actuator_discrete = discretise(d.actuator, T);
        if (d.plant) d.plant_discrete = discretise(*d.plant, T);
    }

    if (el.amplifier.bus_voltage) {
        const double bus = to_double(*el.amplifier.bus_voltage);
        for (Eigen::Index k = 0; k < p; ++k) {
            // The motion that closes the nearest gap: the paper's |x| = g0.
            double amplitude = std::numeric_limits<double>::infinity();
            for (std::size_t j = 0; j < model.pole_count; ++j) {
                const double slope = std::abs(to_double(model.gap_gradient[static_cast<std::size_t>(k)][j].subs(model.nominal)));
                const double gap = to_double(model.gaps[j].subs(model.nominal));
                if (slope > 0) amplitude = std::min(amplitude, gap / slope);
            }
            const double emf = e.E.col(k).cwiseAbs().maxCoeff();  // V per unit velocity
            d.voltage_limit_amplitude.push_back(amplitude);
            d.voltage_limit_hz.push_back(emf > 0 ? bus / (emf * amplitude) / two_pi : std::numeric_limits<double>::infinity());
            // |emf ω a / G_V(jω)| grows with ω wherever G_V flattens out: bisect on a log scale.
            auto referred = [&](double w) { return emf * w * amplitude / std::abs(d.voltage_gain(cd(0, w))); };
            double lo = 1e-3, hi = 1e9;
            if (emf <= 0 || referred(hi) < bus) {
                d.voltage_limit_command_referred_hz.push_back(std::numeric_limits<double>::infinity());
            } else {
                for (int i = 0; i < 200; ++i) {
                    const double mid = std::sqrt(lo * hi);
                    (referred(mid) < bus ? lo : hi) = mid;
                }
                d.voltage_limit_command_referred_hz.push_back(std::sqrt(lo * hi) / two_pi);
            }
        }
    }
    return d;
}

ActuatorFrequencyResponse actuator_frequency_response(const ActuatorDynamics& d, Eigen::Index circuits, Eigen::Index p) {
    constexpr double pi = 3.14159265358979323846;
    const auto& m = d.actuator;
    ActuatorFrequencyResponse out;
    for (int i = 0; i <= 25; ++i) out.frequency_hz.push_back(std::pow(10.0, i / 5.0));
    for (Eigen::Index o = 0; o < p + circuits; ++o)
        for (Eigen::Index i = 0; i < circuits + (o < p ? p : 0); ++i)
            out.series.push_back({m.outputs[static_cast<std::size_t>(o)], m.inputs[static_cast<std::size_t>(i)], {}, {}});
    for (double f : out.frequency_hz) {
        const cd s(0, 2 * pi * f);
        const Eigen::MatrixXcd h = frequency_response(m, s);
        std::size_t k = 0;
        for (Eigen::Index o = 0; o < p + circuits; ++o)
            for (Eigen::Index i = 0; i < circuits + (o < p ? p : 0); ++i, ++k) {
                // A displacement input carries its velocity's term too: F per q with back-EMF.
                const cd value = i < circuits ? h(o, i) : h(o, i) + s * h(o, i + p);
                auto& series = out.series[k];
                series.magnitude.push_back(std::abs(value));
                double phase = std::arg(value) * 180 / pi;
                if (!series.phase_deg.empty()) {
                    while (phase - series.phase_deg.back() > 180) phase -= 360;
                    while (phase - series.phase_deg.back() < -180) phase += 360;
                }
                series.phase_deg.push_back(phase);
            }
    }
    return out;
}

}  // namespace ambc::solve
