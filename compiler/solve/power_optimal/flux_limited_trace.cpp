// Beyond the paper: the power-optimal map with every pole and iron segment
// held within B_sat (power_optimal.hpp, trace_flux_limited), traced by
// predictor (the KKT sensitivity) and corrector (kkt.cpp's Newton) with rows
// added to and released from the active set as they reach B_sat or their
// multiplier changes sign, and a landing on another branch (the direct
// minimisation) where the branch of minima ends inside the feasible set.
#include "solve/power_optimal/power_optimal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "solve/illinois_root.hpp"
#include "solve/power_optimal/direct_minimisation.hpp"
#include "solve/power_optimal/kkt.hpp"

namespace ambc::solve {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

using Active = FluxLimit;

// Newton on the constrained conditions; false when it fails (singular or no
// convergence). With `chord` (the factors of J at the point the prediction
// left) the chord method first: back-substitutions only, to round-off, and
// full Newton from the prediction again only when that does not converge.
bool constrained_newton(const PowerOptimalProblem& p, const FluxMap& flux, const std::vector<Active>& active,
                        const VectorXd& force, VectorXd& z, const EquilibratedLu* chord = nullptr) {
    const Eigen::Index s = p.set_count();
    const double scale = std::max(force.norm(), y_norm(p) * std::max(z.head(s).squaredNorm(), p.bias.squaredNorm()));
    const KktConditions conditions{p, &flux, active};
    const auto measure = [](const VectorXd& r, const VectorXd&) { return r.lpNorm<Eigen::Infinity>(); };
    if (chord) {
        KktNewtonSettings settings;
        settings.max_iterations = 40;
        settings.chord = chord;
        settings.measure = measure;
        // On to round-off (full Newton's last step lands there; a chord step
        // only gains a factor), so a point does not depend on which converged.
        settings.only_improving_below = 1e-12 * scale;
        settings.accept_at_most = 1e-12 * scale;
        settings.stall_ratio = 0.5;
        VectorXd trial = z;
        if (kkt_newton(conditions, force, trial, settings).outcome == KktNewtonOutcome::converged) {
            z = std::move(trial);
            return true;
        }
    }
    KktNewtonSettings settings;
    settings.max_iterations = 40;
    settings.solve = KktSolve::equilibrated_lu;
    settings.measure = measure;
    settings.converged_below = 1e-12 * scale;
    // Past a fold there is no solution and Newton stalls; next to one it
    // still converges, at half the residual per step. Stalling is the
    // common case when a step is shortened towards the capacity, and 40
    // iterations of it were most of a ray's cost.
    settings.stall_ratio = 0.9;
    return kkt_newton(conditions, force, z, settings).outcome == KktNewtonOutcome::converged;
}

// J on the active set at z, factored, and the slope dz/ds = J⁻¹(0, u, 0);
// false when J is singular there.
bool factor_and_slope(const PowerOptimalProblem& p, const FluxMap& flux, const std::vector<Active>& active,
                      const VectorXd& force, const VectorXd& z, const VectorXd& direction,
                      std::optional<EquilibratedLu>& lu, VectorXd& slope) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    Eigen::MatrixXd j;
    KktConditions{p, &flux, active}.evaluate(force, z, nullptr, &j);
    lu.emplace(j);
    if (lu->rcond() < fold_rcond) return false;
    VectorXd rhs = VectorXd::Zero(z.size());
    rhs.segment(s, k) = direction;
    slope = lu->solve(rhs);
    return true;
}

}  // namespace

FluxLimitedRay trace_flux_limited(const PowerOptimalProblem& p, const FluxMap& flux, const VectorXd& direction,
                                  double force_limit, int steps, const std::vector<double>& stops) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    FluxLimitedRay out;
    std::vector<Active> active;
    VectorXd z(s + k);
    z << p.bias, VectorXd::Zero(k);
    double at = 0;
    const double step = force_limit / steps;
    const double land = 1e-12 * force_limit;  // a stop this close is reached
    std::size_t next_stop = 0;
    const auto ratio = [&](const VectorXd& i) { return (flux.per_current * i).cwiseAbs().maxCoeff() / flux.saturation; };
    const auto point_here = [&](double magnitude) {
        FluxLimitedPoint point;
        point.magnitude = magnitude;
        point.currents = z.head(s);
        point.multipliers = z.segment(s, k);
        point.flux_multipliers = z.tail(static_cast<Eigen::Index>(active.size()));
        point.active = active;
        return point;
    };
    const auto record = [&](double magnitude) {
        out.magnitudes.push_back(magnitude);
        out.currents.push_back(z.head(s));
        out.max_flux_ratio = std::max(out.max_flux_ratio, ratio(z.head(s)));
        while (next_stop < stops.size() && stops[next_stop] <= magnitude + land) {
            if (std::abs(stops[next_stop] - magnitude) <= land) {
                // Once more on this active set: a release just before leaves
                // the point off by the dropped multiplier's term.
                VectorXd exact = z;
                if (constrained_newton(p, flux, active, magnitude * direction, exact)) {
                    const VectorXd kept = z;
                    z = exact;
                    out.stop_points.push_back(point_here(magnitude));
                    z = kept;
                }
            }
            ++next_stop;
        }
    };
    record(0);
    // One factorisation of J per point stepped from: the slope of the
    // prediction and the chord corrector's steps, for the step and for the
    // regula falsi of an event inside it.
    VectorXd slope;
    std::optional<EquilibratedLu> lu;
    // `chord`: try the chord corrector first (a regular step, or an event's
    // regula falsi inside one); the shortened steps towards the capacity go
    // to full Newton straight away, where the chord corrector fails.
    const auto advance = [&](double ds, VectorXd& next, bool chord = true) {
        next = z + ds * slope;
        return constrained_newton(p, flux, active, (at + ds) * direction, next, chord ? &*lu : nullptr);
    };
    // The free rows only: a held row sits at B_sat to round-off.
    const auto free_peak = [&](const VectorXd& at_z, Eigen::Index* row, Eigen::Index skip = -1) {
        const VectorXd b = flux.per_current * at_z.head(s);
        double peak = -1;
        for (Eigen::Index r = 0; r < b.size(); ++r) {
            if (r == skip || std::any_of(active.begin(), active.end(), [&](const Active& a) { return a.row == r; })) continue;
            if (std::abs(b(r)) > peak) {
                peak = std::abs(b(r));
                *row = r;
            }
        }
        return peak / flux.saturation - 1;
    };
    // How far the held rows' multipliers are on the wrong side: > 0 for a
    // row that would rather leave B_sat. (Stationarity reads Q(i − i_o) + …
    // + μ_r Φ_r = 0, and σ_r Φ_r i ≤ B_sat needs μ_r σ_r ≥ 0.) Scaled by the
    // size of a stationarity term, ‖Q‖·‖i‖, over ‖Φ_r‖.
    const auto release_need = [&](const VectorXd& at_z, std::size_t* which) {
        const double mu_scale = p.Q.lpNorm<Eigen::Infinity>() * at_z.head(s).norm();
        double worst = -std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < active.size(); ++c) {
            const double mu = at_z(s + k + static_cast<Eigen::Index>(c));
            const double v = -mu * active[c].sign * flux.per_current.row(active[c].row).norm() / mu_scale;
            if (v > worst) {
                worst = v;
                *which = c;
            }
        }
        return worst;
    };
    constexpr double release_tolerance = 1e-10;
    constexpr double dependent_gradients = 1e-3;
    // Where a branch of minima ends, the direct minimisation from the bias
    // (an independent landing point, no continuation) a hundredth of a step
    // further, where the ending branch is no minimum any more (at its end it
    // still is one, just, and the direct minimisation may land on it), with
    // its rows at B_sat; then Newton on those rows back at this magnitude.
    // False when it lands where the trace already is, Newton fails, or the
    // multipliers are not a minimum's.
    double landed_at = -std::numeric_limits<double>::infinity();
    const auto land_on_another_branch = [&]() {
        // Once per magnitude: landing twice on the same spot is a cycle.
        if (std::abs(at - landed_at) <= land) return false;
        landed_at = at;
        const double further = std::min(at + 0.01 * step, force_limit);
        DirectResult direct;
        try {
            direct = direct_minimise(p, further * direction, &flux);
        } catch (const PowerOptimalError&) {
            return false;
        }
        std::vector<Active> landed;
        const VectorXd b = flux.per_current * direct.currents;
        for (Eigen::Index r = 0; r < b.size(); ++r)
            if (std::abs(b(r)) >= (1 - 1e-9) * flux.saturation) landed.push_back({r, b(r) > 0 ? 1.0 : -1.0});
        const auto same_rows = [&] {
            if (landed.size() != active.size()) return false;
            for (const auto& l : landed)
                if (std::none_of(active.begin(), active.end(), [&](const Active& a) { return a.row == l.row && a.sign == l.sign; })) return false;
            return true;
        };
        // λ and μ from stationarity, by least squares.
        const auto a = static_cast<Eigen::Index>(landed.size());
        MatrixXd g(s, k + a);
        for (Eigen::Index d = 0; d < k; ++d) g.col(d) = p.Y[static_cast<std::size_t>(d)] * direct.currents;
        for (Eigen::Index q = 0; q < a; ++q) g.col(k + q) = flux.per_current.row(landed[static_cast<std::size_t>(q)].row).transpose();
        VectorXd trial(s + k + a);
        trial << direct.currents, g.colPivHouseholderQr().solve(-(p.Q * (direct.currents - p.bias)));
        if (!constrained_newton(p, flux, landed, further * direction, trial) ||
            !constrained_newton(p, flux, landed, at * direction, trial))
            return false;
        if ((trial.head(s) - z.head(s)).norm() <= 1e-6 * z.head(s).norm() && same_rows()) return false;
        std::swap(active, landed);
        VectorXd previous = std::move(z);
        z = std::move(trial);
        std::size_t c = 0;
        if (release_need(z, &c) > release_tolerance) {
            std::swap(active, landed);
            z = std::move(previous);
            return false;
        }
        out.branch_jumps.push_back({at, (z.head(s) - previous.head(s)).norm() / previous.head(s).norm()});
        return true;
    };
    // The smallest magnitude a corrector has failed at on this active set:
    // past the capacity there is no solution, so a step from further along
    // that lands beyond it is not tried again. (Each halving towards the
    // capacity used to start from the full step and fail ~20 times; most of
    // a ray's cost.) But a corrector also fails from a prediction too long
    // for the curvature, short of the capacity (on the 12-pole stator a
    // 4.7 N step towards 48° did, and the trace took that magnitude for the
    // capacity): a prediction at most half as long as the last one that
    // failed is tried beyond it too.
    double failed_at = std::numeric_limits<double>::infinity();
    double failed_ds = 0;  // the step of that last failure
    Eigen::Index just_released = -1;  // the row released where this step starts
    // The branch ends in a fold. At the capacity the force and held-row
    // gradients turn dependent there (the force cannot grow within B_sat
    // whatever the power: LICQ fails, the multipliers diverge); where they
    // stay independent it is the power's second-order condition that fails,
    // the branch of minima ends inside the feasible set, and the map goes on
    // on another branch.
    const auto past_interior_fold = [&]() {
        MatrixXd a(k + static_cast<Eigen::Index>(active.size()), s);
        for (Eigen::Index d = 0; d < k; ++d) a.row(d) = (p.Y[static_cast<std::size_t>(d)] * z.head(s)).transpose();
        for (std::size_t c = 0; c < active.size(); ++c) a.row(k + static_cast<Eigen::Index>(c)) = flux.per_current.row(active[c].row);
        for (Eigen::Index r = 0; r < a.rows(); ++r) a.row(r).normalize();
        const VectorXd sv = Eigen::JacobiSVD<MatrixXd>(a).singularValues();
        if (sv(sv.size() - 1) < dependent_gradients * sv(0)) return false;
        if (!land_on_another_branch()) return false;
        failed_at = std::numeric_limits<double>::infinity();
        failed_ds = 0;
        just_released = -1;
        return true;
    };
    while (at < force_limit - 1e-12 * force_limit) {
        double ds = std::min(step, force_limit - at);
        if (next_stop < stops.size() && stops[next_stop] > at + land) ds = std::min(ds, stops[next_stop] - at);
        VectorXd next;
        if (!factor_and_slope(p, flux, active, at * direction, z, direction, lu, slope)) {
            if (past_interior_fold()) continue;
            break;
        }
        // Shorter steps near the end of the branch, down to a relative 1e-9.
        bool ok = false;
        for (bool first = true;; first = false) {
            const bool beyond = !(at + ds < failed_at);
            if (!beyond || ds <= 0.5 * failed_ds) {
                ok = advance(ds, next, first);
                if (ok) break;
                if (!beyond) failed_at = at + ds;
                failed_ds = ds;
            }
            if (ds <= 1e-9 * force_limit) break;
            ds *= 0.5;
        }
        if (!ok) {
            if (past_interior_fold()) continue;
            break;
        }
        const Eigen::Index released_here = just_released;
        just_released = -1;
        std::size_t leaving = 0;
        const double need = release_need(next, &leaving);
        bool release = need > release_tolerance;
        if (release) {
            // A held row's multiplier crosses zero inside this step: find
            // where, as for a row reaching B_sat, and release it there, where
            // the point is a KKT point with the row held and without. (At the
            // end of the step the released point is off by the multiplier's
            // term, and the row may be past the point where releasing it
            // keeps it within B_sat.)
            std::size_t dummy = 0;
            // A row added where the step starts has μ = 0 there: the first
            // secant would sit at the start, so the first point bisects.
            const double need_start = release_need(z, &dummy);
            RootBracket bracket{0, ds, need_start < -1e-12 ? need_start : -need, need};
            VectorXd held = z;
            double held_at = 0;
            const auto need_at = [&](double mid) {
                VectorXd trial;
                if (!advance(mid, trial)) return std::numeric_limits<double>::quiet_NaN();
                std::size_t c = 0;
                const double v = release_need(trial, &c);
                if (v > 0) leaving = c;
                else {
                    held = std::move(trial);
                    held_at = mid;
                }
                return v;
            };
            const auto at_zero = [](double, double v) { return v <= 0 && v > -1e-13; };
            illinois_root(need_at, bracket, 60, 1e-13 * force_limit, at_zero);
            // The step ends there; a free row over B_sat by then reached it
            // first, and that event is placed inside the shorter step below.
            Eigen::Index row = 0;
            if (free_peak(held, &row) > 1e-12) release = false;
            ds = held_at;
            next = std::move(held);
        }
        Eigen::Index worst = 0;
        double over = free_peak(next, &worst);
        if (over > 1e-12) {
            // A new row reaches B_sat inside this step: find where by
            // regula falsi (Illinois) on the free rows' peak, smooth along
            // the step except where two rows swap, then hold it there.
            // Bisection took ~45 steps of Newton per event here, regula falsi ~6.
            // A row released where this step starts sits at B_sat there, on
            // its way inside (checked at its release): the peak of the others
            // places the first secant, which would otherwise sit at the start.
            RootBracket bracket{0, ds, free_peak(z, &worst, released_here), over};
            Eigen::Index at_hi = worst;
            free_peak(next, &at_hi);
            VectorXd below = z;
            const auto peak_at = [&](double mid) {
                VectorXd trial;
                if (!advance(mid, trial)) return std::numeric_limits<double>::quiet_NaN();
                Eigen::Index row = 0;
                const double f_mid = free_peak(trial, &row);
                if (f_mid > 0) at_hi = row;
                else below = std::move(trial);
                return f_mid;
            };
            const auto at_saturation = [](double, double f_mid) { return f_mid <= 0 && f_mid > -1e-13; };  // to round-off
            const double lo = illinois_root(peak_at, bracket, 60, 1e-13 * force_limit, at_saturation).lo;
            worst = at_hi;
            const double b_worst = flux.per_current.row(worst).dot(below.head(s));
            at += lo;
            z = below;
            active.push_back({worst, b_worst > 0 ? 1.0 : -1.0});
            VectorXd extended(z.size() + 1);
            extended << z, 0.0;
            z = extended;
            if (!constrained_newton(p, flux, active, at * direction, z)) break;
            failed_at = std::numeric_limits<double>::infinity();
            failed_ds = 0;
            continue;
        }
        at += ds;
        z = next;
        if (release) {
            const auto c = static_cast<Eigen::Index>(leaving);
            const FluxLimit released = active[leaving];
            active.erase(active.begin() + c);
            VectorXd reduced(z.size() - 1);
            reduced << z.head(s + k + c), z.tail(z.size() - s - k - c - 1);
            z = reduced;
            failed_at = std::numeric_limits<double>::infinity();
            failed_ds = 0;
            just_released = released.row;
            // Released, the row must move inside B_sat. Where it would leave
            // instead (held, its multiplier turns negative; free, it crosses
            // B_sat) the point is no minimum past here on either active set:
            // the branch of minima ends, and the map goes on on another.
            if (factor_and_slope(p, flux, active, at * direction, z, direction, lu, slope) &&
                released.sign * flux.per_current.row(released.row).dot(slope.head(s)) > 0) {
                if (!land_on_another_branch()) break;
                just_released = -1;
            }
        }
        record(at);
    }
    // At the fold Newton converges only linearly (the Jacobian is turning
    // singular), so the last point stopped at the continuation's tolerance;
    // plain Newton steps, kept while they lower the residual, take it to
    // round-off for the table.
    KktNewtonSettings polish;
    polish.max_iterations = 30;
    polish.solve = KktSolve::least_squares;
    polish.measure = [](const VectorXd& r, const VectorXd&) { return r.lpNorm<Eigen::Infinity>(); };
    polish.stop_at = 0;
    polish.only_improving_below = std::numeric_limits<double>::infinity();
    kkt_newton(KktConditions{p, &flux, active}, at * direction, z, polish);
    out.capacity = at;
    out.end = point_here(at);
    for (const auto& a : active) out.active_at_end.push_back(flux.names[static_cast<std::size_t>(a.row)]);
    return out;
}

FluxLimitedCheck check_flux_limited_point(const PowerOptimalProblem& p, const FluxMap& flux, const VectorXd& force,
                                          const FluxLimitedPoint& point) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    const auto a = static_cast<Eigen::Index>(point.active.size());
    VectorXd z(s + k + a);
    z << point.currents, point.multipliers, point.flux_multipliers;
    VectorXd r;
    KktConditions{p, &flux, point.active}.evaluate(force, z, &r, nullptr);
    FluxLimitedCheck check;
    const double c = current_scale(p, point.currents);
    const double stationarity = r.head(s).lpNorm<Eigen::Infinity>() / (p.Q.lpNorm<Eigen::Infinity>() * c);
    const double forces = r.segment(s, k).lpNorm<Eigen::Infinity>() / std::max(force.lpNorm<Eigen::Infinity>(), y_norm(p) * c * c);
    const double held = a ? r.tail(a).lpNorm<Eigen::Infinity>() / flux.saturation : 0.0;
    check.residual = std::max({stationarity, forces, held});
    check.max_flux_ratio = (flux.per_current * point.currents).cwiseAbs().maxCoeff() / flux.saturation;
    const double mu_scale = p.Q.lpNorm<Eigen::Infinity>() * point.currents.norm();
    for (Eigen::Index q = 0; q < a; ++q) {
        const auto& held_row = point.active[static_cast<std::size_t>(q)];
        const double row_norm = flux.per_current.row(held_row.row).norm();
        if (point.flux_multipliers(q) * held_row.sign < -1e-8 * mu_scale / row_norm) check.multiplier_signs = false;
    }
    return check;
}

}  // namespace ambc::solve
