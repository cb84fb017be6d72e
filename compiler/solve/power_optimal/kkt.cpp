#include "solve/power_optimal/kkt.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace ambc::solve {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double y_norm(const PowerOptimalProblem& p) {
    double n = 0;
    for (const auto& y : p.Y) n = std::max(n, y.lpNorm<Eigen::Infinity>());
    return n;
}

double current_scale(const PowerOptimalProblem& p, const VectorXd& currents) {
    return std::max(currents.lpNorm<Eigen::Infinity>(), p.bias.lpNorm<Eigen::Infinity>());
}

std::string direction_text(const PowerOptimalProblem& p, const VectorXd& direction, int digits) {
    std::string s = "(";
    for (Eigen::Index j = 0; j < direction.size(); ++j) {
        s += (j ? ", " : "");
        const auto& name = static_cast<std::size_t>(j) < p.force_names.size() ? p.force_names[static_cast<std::size_t>(j)]
                                                                              : "f" + std::to_string(j + 1);
        s += fmt::format("{} {:.{}g}", name, direction(j), digits);
    }
    return s + ")";
}

void KktConditions::evaluate(const VectorXd& force, const VectorXd& z, VectorXd* r, MatrixXd* j) const {
    // Blocks of z and one Y_j·i per dof, reused: the table build evaluates
    // these conditions tens of thousands of times at sizes near 10, where
    // allocating each temporary cost more than its arithmetic.
    const PowerOptimalProblem& p = problem;
    const Eigen::Index s = p.set_count(), k = p.dof_count(), a = static_cast<Eigen::Index>(active.size());
    const auto i = z.head(s);
    const auto lambda = z.segment(s, k);
    const auto mu = z.tail(a);
    VectorXd yi(s);
    if (r) {
        r->resize(s + k + a);
        auto stationarity = r->head(s);
        stationarity.noalias() = p.Q * (i - p.bias);
        for (Eigen::Index d = 0; d < k; ++d) {
            yi.noalias() = p.Y[static_cast<std::size_t>(d)] * i;
            stationarity += lambda(d) * yi;
            (*r)(s + d) = i.dot(yi) - force(d);
        }
        for (Eigen::Index c = 0; c < a; ++c) {
            const auto row = flux->per_current.row(active[static_cast<std::size_t>(c)].row);
            stationarity += mu(c) * row.transpose();
            (*r)(s + k + c) = row.dot(i) - active[static_cast<std::size_t>(c)].sign * flux->saturation;
        }
    }
    if (j) {
        j->resize(s + k + a, s + k + a);
        j->setZero();
        j->topLeftCorner(s, s) = p.Q;
        for (Eigen::Index d = 0; d < k; ++d) {
            const auto& y = p.Y[static_cast<std::size_t>(d)];
            j->topLeftCorner(s, s) += lambda(d) * y;
            yi.noalias() = y * i;
            j->block(0, s + d, s, 1) = yi;
            j->block(s + d, 0, 1, s) = 2 * yi.transpose();  // d(i'Y i) = 2 i'Y di
        }
        for (Eigen::Index c = 0; c < a; ++c) {
            const auto row = flux->per_current.row(active[static_cast<std::size_t>(c)].row);
            j->block(0, s + k + c, s, 1) = row.transpose();
            j->block(s + k + c, 0, 1, s) = row;
        }
    }
}

EquilibratedLu::EquilibratedLu(const MatrixXd& j) : row_(j.rows()), col_(j.cols()) {
    MatrixXd m = j;
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        const double scale = m.row(r).lpNorm<Eigen::Infinity>();
        if (scale == 0) return;  // a zero row: singular, rcond stays 0
        row_(r) = 1 / scale;
        m.row(r) *= row_(r);
    }
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
        const double scale = m.col(c).lpNorm<Eigen::Infinity>();
        if (scale == 0) return;
        col_(c) = 1 / scale;
        m.col(c) *= col_(c);
    }
    lu_.compute(m);
    rcond_ = lu_.rcond();
}

// In place after the first product: Eigen permutes and back-substitutes a
// solve's destination in place, so this is one heap vector (the result),
// not three; the table build solves three times a node.
VectorXd EquilibratedLu::solve(const VectorXd& rhs) const {
    VectorXd x = row_.cwiseProduct(rhs);
    x = lu_.solve(x);
    x.array() *= col_.array();
    return x;
}

KktNewtonResult kkt_newton(const KktConditions& conditions, const VectorXd& force, VectorXd& z,
                           const KktNewtonSettings& settings) {
    VectorXd r, step, trial, r_trial;  // kept across iterations: sized once
    MatrixXd j;
    conditions.evaluate(force, z, &r, nullptr);
    double current = settings.measure(r, z);
    for (int iteration = 0; iteration < settings.max_iterations; ++iteration) {
        if (!(current > settings.stop_at)) break;
        if (settings.chord) {
            step = settings.chord->solve(r);
        } else {
            conditions.evaluate(force, z, nullptr, &j);
            switch (settings.solve) {
            case KktSolve::lu:
            case KktSolve::equilibrated_lu: {
                const EquilibratedLu lu(j);
                if (lu.rcond() < fold_rcond) return {KktNewtonOutcome::singular, current};
                step = settings.solve == KktSolve::lu ? VectorXd(j.partialPivLu().solve(r)) : lu.solve(r);
                break;
            }
            case KktSolve::least_squares:
                step = j.completeOrthogonalDecomposition().solve(r);
                break;
            }
        }
        trial = z - step;
        conditions.evaluate(force, trial, &r_trial, nullptr);
        const double measured = settings.measure(r_trial, trial);
        // Quadratic convergence ends in round-off: there a step that does not help is not taken.
        if (current < settings.only_improving_below && !(measured < current)) break;
        z.swap(trial);
        r.swap(r_trial);
        if (measured < settings.converged_below) return {KktNewtonOutcome::converged, measured};
        if (settings.stall_ratio > 0 && iteration >= 2 && measured > settings.stall_ratio * current)
            return {measured <= settings.accept_at_most ? KktNewtonOutcome::converged : KktNewtonOutcome::not_converged,
                    measured};
        current = measured;
    }
    return {current <= settings.accept_at_most ? KktNewtonOutcome::converged : KktNewtonOutcome::not_converged, current};
}

// ---------------------------------------------------------------------------
// The unconstrained conditions (eq 14-15): the public API of power_optimal.hpp.

namespace {

const std::vector<FluxLimit> no_rows_held;

// relative_residual's measure, from a residual already evaluated.
double relative_measure(const PowerOptimalProblem& p, const VectorXd& force, const VectorXd& r, const VectorXd& currents) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    const double c = current_scale(p, currents);
    const double stationarity = r.head(s).lpNorm<Eigen::Infinity>() / (p.Q.lpNorm<Eigen::Infinity>() * c);
    const double forces = r.segment(s, k).lpNorm<Eigen::Infinity>() / std::max(force.lpNorm<Eigen::Infinity>(), y_norm(p) * c * c);
    return std::max(stationarity, forces);
}

}  // namespace

double relative_residual(const PowerOptimalProblem& p, const VectorXd& force, const VectorXd& currents,
                         const VectorXd& multipliers) {
    VectorXd z(currents.size() + multipliers.size()), r;
    z << currents, multipliers;
    KktConditions{p, nullptr, no_rows_held}.evaluate(force, z, &r, nullptr);
    return relative_measure(p, force, r, currents);
}

MatrixXd kkt_matrix(const PowerOptimalProblem& p, const VectorXd& i, const VectorXd& lambda) {
    VectorXd z(i.size() + lambda.size());
    z << i, lambda;
    MatrixXd j;
    KktConditions{p, nullptr, no_rows_held}.evaluate(VectorXd::Zero(lambda.size()), z, nullptr, &j);
    return j;
}

namespace {
// A corrected point of eq 14, by full Newton steps or chord steps alike:
// iteration stops at `corrected`, and a point counts once steps stop helping
// at `acceptable` (relative_measure).
constexpr double corrected = 1e-14;
constexpr double acceptable = 1e-12;
}  // namespace

OptimalPoint newton_correct(const PowerOptimalProblem& p, const VectorXd& force, const VectorXd& currents,
                            const VectorXd& multipliers) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    VectorXd z(s + k);
    z << currents, multipliers;
    KktNewtonSettings settings;
    settings.max_iterations = 60;
    settings.solve = KktSolve::lu;
    settings.measure = [&](const VectorXd& r, const VectorXd& at) { return relative_measure(p, force, r, at.head(s)); };
    settings.stop_at = corrected;
    settings.only_improving_below = acceptable;
    settings.accept_at_most = acceptable;
    const KktNewtonResult result = kkt_newton(KktConditions{p, nullptr, no_rows_held}, force, z, settings);
    if (result.outcome == KktNewtonOutcome::singular)
        throw PowerOptimalError("the KKT matrix of eq 15 is singular at the requested force " + direction_text(p, force));
    if (result.outcome != KktNewtonOutcome::converged)
        throw PowerOptimalError(fmt::format("Newton on the optimality conditions (eq 14) did not converge at force {} "
                                            "(relative residual {:.3g})",
                                            direction_text(p, force), result.measure));
    return {force, z.head(s), z.tail(k), result.measure};
}

VectorXd sensitivity(const PowerOptimalProblem& p, const OptimalPoint& at, const VectorXd& df) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    VectorXd rhs = VectorXd::Zero(s + k);
    rhs.tail(k) = df;
    return kkt_matrix(p, at.currents, at.multipliers).partialPivLu().solve(rhs);
}

namespace {

// d/db [J(z) z_a] = J z_ab + J'(z)[z_b] z_a = d(0, a)/db: the right-hand side
// of J z_ab, J'(z)[z_b] z_a being the coupling.
VectorXd second_sensitivity_rhs(const PowerOptimalProblem& p, const VectorXd& za, const VectorXd& zb,
                                const VectorXd& db_rhs) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    VectorXd coupling = VectorXd::Zero(s + k);
    // The table build runs this at every node; the two products, once each
    // and into vectors made once, were three heap temporaries a dof.
    VectorXd y_za(s), y_zb(s);
    for (Eigen::Index d = 0; d < k; ++d) {
        const auto& y = p.Y[static_cast<std::size_t>(d)];
        y_za.noalias() = y * za.head(s);
        y_zb.noalias() = y * zb.head(s);
        // top-left block Σ λ_d Y_d varies with λ_b; columns Y_d i vary with i_b; rows 2 i'Y_d too.
        coupling.head(s) += zb(s + d) * y_za + za(s + d) * y_zb;
        coupling(s + d) = 2 * zb.head(s).dot(y_za);
    }
    return db_rhs - coupling;
}

}  // namespace

VectorXd second_sensitivity(const PowerOptimalProblem& p, const OptimalPoint& at, const VectorXd& za,
                            const VectorXd& zb, const VectorXd& db_rhs) {
    return kkt_matrix(p, at.currents, at.multipliers).partialPivLu().solve(second_sensitivity_rhs(p, za, zb, db_rhs));
}

VectorXd sensitivity(const EquilibratedLu& lu, const VectorXd& df) {
    VectorXd rhs = VectorXd::Zero(lu.size());
    rhs.tail(df.size()) = df;
    return lu.solve(rhs);
}

VectorXd second_sensitivity(const PowerOptimalProblem& p, const EquilibratedLu& lu, const VectorXd& za,
                            const VectorXd& zb, const VectorXd& db_rhs) {
    return lu.solve(second_sensitivity_rhs(p, za, zb, db_rhs));
}

std::optional<OptimalPoint> chord_correct(const PowerOptimalProblem& p, const EquilibratedLu& lu, const VectorXd& force,
                                          const VectorXd& start) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    VectorXd z = start;
    KktNewtonSettings settings;
    settings.max_iterations = 12;
    settings.chord = &lu;
    settings.measure = [&](const VectorXd& r, const VectorXd& at) { return relative_measure(p, force, r, at.head(s)); };
    settings.stop_at = corrected;
    settings.only_improving_below = std::numeric_limits<double>::infinity();  // a chord step that does not help ends it
    settings.accept_at_most = acceptable;
    const KktNewtonResult result = kkt_newton(KktConditions{p, nullptr, no_rows_held}, force, z, settings);
    if (result.outcome != KktNewtonOutcome::converged) return std::nullopt;
    return OptimalPoint{force, z.head(s), z.tail(k), result.measure};
}

}  // namespace ambc::solve
