// The continuation of the power-optimal inverse (power paper §3, eq 15):
// the bias check of eq 10-11, the ray traced by predictor-corrector steps (CVODE
// where they fail) with a Newton-corrected node at each table magnitude and the
// fold located between nodes, and the
// saturation point along a traced ray. The conditions and the Newton are
// kkt.cpp's; the flux-limited trace is flux_limited_trace.cpp.
#include "solve/power_optimal/power_optimal.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <memory>
#include <optional>

#include "solve/illinois_root.hpp"
#include "solve/power_optimal/kkt.hpp"

namespace ambc::solve {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct RayContext {
    const PowerOptimalProblem* problem = nullptr;
    VectorXd direction;
    bool singular = false;
};

int continuation_rhs(realtype, N_Vector y, N_Vector ydot, void* user) {
    auto* ctx = static_cast<RayContext*>(user);
    const auto& p = *ctx->problem;
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    const Eigen::Map<const VectorXd> z(N_VGetArrayPointer(y), s + k);
    const MatrixXd j = kkt_matrix(p, z.head(s), z.tail(k));
    if (EquilibratedLu(j).rcond() < fold_rcond) {
        ctx->singular = true;
        return -1;  // unrecoverable: CVODE stops and the caller reports the fold
    }
    VectorXd rhs = VectorXd::Zero(s + k);
    rhs.tail(k) = ctx->direction;
    Eigen::Map<VectorXd>(N_VGetArrayPointer(ydot), s + k) = j.partialPivLu().solve(rhs);
    return 0;
}

struct CvodeDeleter {
    void operator()(void* mem) const { CVodeFree(&mem); }
};
struct ContextDeleter {
    void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
    void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct SolverDeleter {
    void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};

}  // namespace

void check_bias(const PowerOptimalProblem& p) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    if (p.Q.rows() != s || p.Q.cols() != s) throw PowerOptimalError("the weighting Q must be square, one row per coil carrying current");
    if ((p.Q - p.Q.transpose()).lpNorm<Eigen::Infinity>() > 1e-12 * p.Q.lpNorm<Eigen::Infinity>())
        throw PowerOptimalError("the weighting Q must be symmetric");
    Eigen::LLT<MatrixXd> llt(p.Q);
    if (llt.info() != Eigen::Success) throw PowerOptimalError("the weighting Q must be positive definite");
    if (k > s) throw PowerOptimalError(fmt::format("{} forces cannot be set independently by {} coil currents", k, s));

    const double scale = y_norm(p) * p.bias.squaredNorm();
    if (scale == 0) throw BiasError("the bias i_o is zero: every force change about f = 0 would be slew-rate limited (power paper eq 8)");
    MatrixXd h(k, s);
    for (Eigen::Index j = 0; j < k; ++j) {
        const auto& y = p.Y[static_cast<std::size_t>(j)];
        const double f0 = p.bias.dot(y * p.bias);
        if (std::abs(f0) > 1e-10 * scale)
            throw BiasError(fmt::format(
                "the bias i_o produces a force {:.6g} along {} at zero requested force (i_o'X i_o must be 0, power paper "
                "eq 10): this bias cannot avoid slew-rate limiting",
                f0, static_cast<std::size_t>(j) < p.force_names.size() ? p.force_names[static_cast<std::size_t>(j)] : "?"));
        h.row(j) = (y * p.bias).transpose();
    }
    Eigen::JacobiSVD<MatrixXd> svd(h);
    const auto& sigma = svd.singularValues();
    if (sigma(k - 1) <= 1e-9 * y_norm(p) * p.bias.norm())
        throw BiasError(fmt::format(
            "H[i_o] has rank below {} (power paper eq 11): some force direction cannot be changed at f = 0 with finite "
            "di/dt, so this bias cannot avoid slew-rate limiting",
            k));
}

namespace {

RayNodes integrate(const PowerOptimalProblem& p, const VectorXd& start_force, const VectorXd& start_currents,
                   const VectorXd& start_multipliers, const VectorXd& direction, const std::vector<double>& magnitudes);
RayNodes integrate_cvode(const PowerOptimalProblem& p, const VectorXd& start_force, const VectorXd& start_currents,
                         const VectorXd& start_multipliers, const VectorXd& direction,
                         const std::vector<double>& magnitudes);

}  // namespace

RayNodes trace_ray(const PowerOptimalProblem& p, const VectorXd& direction, const std::vector<double>& magnitudes) {
    return integrate(p, VectorXd::Zero(p.dof_count()), p.bias, VectorXd::Zero(p.dof_count()), direction, magnitudes);
}

OptimalPoint continue_along(const PowerOptimalProblem& p, const OptimalPoint& from, const VectorXd& to) {
    const VectorXd step = to - from.force;
    const double length = step.norm();
    if (length == 0) return from;
    const RayNodes nodes = integrate(p, from.force, from.currents, from.multipliers, step / length, {length});
    if (nodes.fold) throw PowerOptimalError("the continuation path meets a singular KKT matrix");
    return nodes.nodes.back();
}

namespace {

// The ray by predictor-corrector steps (issue 17): from a point z(t) on the
// branch, its slope z' = J⁻¹(0, u) and curvature z'' (second_sensitivity)
// predict z(t + h) to O(h³), and Newton on eq 14 corrects it, usually in one
// or two iterations, so a table node costs a few LU factorisations instead of
// the tens of right-hand sides (each an LU) of an ODE solver's segment. A
// step whose corrector fails or moves the prediction by more than a tenth of
// the step is halved; a segment that needs steps below 1/64 of its length
// (the branch turning fast, near a fold) is handed to CVODE, which earns its
// place there with its error control. Nodes are Newton-corrected to the same
// tolerance either way, and the fold tests are the ODE's: the slope's
// equilibrated condition number and a change of sign of det J between nodes.
RayNodes integrate(const PowerOptimalProblem& p, const VectorXd& start_force, const VectorXd& start_currents,
                   const VectorXd& start_multipliers, const VectorXd& direction, const std::vector<double>& magnitudes) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    RayNodes out;
    const auto factor = [&](const OptimalPoint& at) { return EquilibratedLu(kkt_matrix(p, at.currents, at.multipliers)); };
    const auto det_sign = [&](const OptimalPoint& at) { return factor(at).determinant_sign(); };
    OptimalPoint here{start_force, start_currents, start_multipliers, 0};
    // One factorisation per accepted point: its fold test, det J's sign, the
    // slope and curvature of the next prediction, and the chord corrector's steps.
    EquilibratedLu lu = factor(here);
    const double det_sign0 = lu.determinant_sign();
    double t = 0;
    double step_try = std::numeric_limits<double>::infinity();
    for (double target : magnitudes) {
        const double segment = target - t;
        while (t < target) {
            if (lu.rcond() < fold_rcond) {
                out.fold = Fold{t, direction};
                return out;
            }
            const VectorXd slope = sensitivity(lu, direction);
            const VectorXd curvature = second_sensitivity(p, lu, slope, slope, VectorXd::Zero(s + k));
            double step = std::min(target - t, step_try);
            std::optional<OptimalPoint> next;
            while (step >= segment / 64) {
                const VectorXd predicted = slope * step + curvature * (step * step / 2);
                VectorXd z(s + k);
                z << here.currents + predicted.head(s), here.multipliers + predicted.tail(k);
                const VectorXd force = start_force + (t + step) * direction;
                std::optional<OptimalPoint> at = chord_correct(p, lu, force, z);
                if (!at) {
                    try {
                        at = newton_correct(p, force, z.head(s), z.tail(k));
                    } catch (const PowerOptimalError&) {
                    }
                }
                if (at) {
                    VectorXd moved(s + k);
                    moved << at->currents - here.currents, at->multipliers - here.multipliers;
                    if ((moved - predicted).lpNorm<Eigen::Infinity>() <= 0.1 * predicted.lpNorm<Eigen::Infinity>()) {
                        next = std::move(at);
                        break;
                    }
                }
                step /= 2;
            }
            if (!next) {  // the branch turns too fast for the predictor: CVODE to the node
                const RayNodes rest = integrate_cvode(p, start_force + t * direction, here.currents, here.multipliers,
                                                      direction, {target - t});
                if (rest.fold) {
                    out.fold = Fold{t + rest.fold->magnitude, direction};
                    return out;
                }
                here = rest.nodes.back();
                here.force = start_force + target * direction;
                t = target;
            } else {
                t = step >= target - t ? target : t + step;
                here = std::move(*next);
                step_try = 2 * step;
            }
            lu = factor(here);
        }
        // A singular point stepped over between nodes (the branch can stay
        // smooth through a bifurcation) shows as a change of sign of det J.
        // Bisection between the nodes locates it.
        if (lu.determinant_sign() != det_sign0) {
            double lo = out.nodes.empty() ? 0.0 : magnitudes[out.nodes.size() - 1], hi = target;
            OptimalPoint below = out.nodes.empty()
                                     ? OptimalPoint{start_force, start_currents, start_multipliers, 0}
                                     : out.nodes.back();
            while (hi - lo > 1e-10 * hi) {
                const double mid = 0.5 * (lo + hi);
                try {
                    const VectorXd dz = sensitivity(p, below, direction);
                    const OptimalPoint at = newton_correct(p, start_force + mid * direction,
                                                           below.currents + (mid - lo) * dz.head(s),
                                                           below.multipliers + (mid - lo) * dz.tail(k));
                    if (det_sign(at) == det_sign0) {
                        lo = mid;
                        below = at;
                    } else {
                        hi = mid;
                    }
                } catch (const PowerOptimalError&) {
                    hi = mid;  // singular to working precision: at the fold
                }
            }
            out.fold = Fold{0.5 * (lo + hi), direction};
            return out;
        }
        out.nodes.push_back(here);
        out.factors.push_back(lu);
    }
    return out;
}

RayNodes integrate_cvode(const PowerOptimalProblem& p, const VectorXd& start_force, const VectorXd& start_currents,
                         const VectorXd& start_multipliers, const VectorXd& direction,
                         const std::vector<double>& magnitudes) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    const Eigen::Index n = s + k;
    RayNodes out;

    RayContext ctx;
    ctx.problem = &p;
    ctx.direction = direction;

    SUNContext raw_context = nullptr;
    if (SUNContext_Create(nullptr, &raw_context) != 0) throw PowerOptimalError("SUNDIALS: cannot create a context");
    std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> context(raw_context);
    std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y(N_VNew_Serial(n, raw_context));
    std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> tolerances(N_VNew_Serial(n, raw_context));
    Eigen::Map<VectorXd> state(N_VGetArrayPointer(y.get()), n);
    state << start_currents, start_multipliers;

    const double c0 = p.bias.lpNorm<Eigen::Infinity>();
    const double lambda0 = p.Q.lpNorm<Eigen::Infinity>() / y_norm(p);
    Eigen::Map<VectorXd> atol(N_VGetArrayPointer(tolerances.get()), n);
    atol.head(s).setConstant(1e-12 * c0);
    atol.tail(k).setConstant(1e-12 * lambda0);

    std::unique_ptr<void, CvodeDeleter> cvode(CVodeCreate(CV_ADAMS, raw_context));
    if (!cvode || CVodeInit(cvode.get(), continuation_rhs, 0.0, y.get()) != CV_SUCCESS ||
        CVodeSVtolerances(cvode.get(), 1e-10, tolerances.get()) != CV_SUCCESS ||
        CVodeSetUserData(cvode.get(), &ctx) != CV_SUCCESS || CVodeSetMaxNumSteps(cvode.get(), 100000) != CV_SUCCESS)
        throw PowerOptimalError("SUNDIALS: cannot set up CVODE");
    // A non-stiff ODE whose right-hand side is already a linear solve:
    // fixed-point iteration needs no Jacobian of it.
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, SolverDeleter> nls(
        SUNNonlinSol_FixedPoint(y.get(), 0, raw_context));
    if (!nls || CVodeSetNonlinearSolver(cvode.get(), nls.get()) != CV_SUCCESS)
        throw PowerOptimalError("SUNDIALS: cannot attach the fixed-point solver");

    const double det_sign0 =
        kkt_matrix(p, start_currents, start_multipliers).partialPivLu().determinant() > 0 ? 1.0 : -1.0;
    realtype t = 0;
    for (double target : magnitudes) {
        if (target > t) {
            CVodeSetStopTime(cvode.get(), target);
            const int flag = CVode(cvode.get(), target, y.get(), &t, CV_NORMAL);
            if (flag < 0) {
                realtype reached = t;
                CVodeGetCurrentTime(cvode.get(), &reached);
                out.fold = Fold{reached, direction};
                return out;
            }
        }
        OptimalPoint point = newton_correct(p, start_force + target * direction, state.head(s), state.tail(k));
        // A singular point stepped over between nodes (the ODE need not blow up
        // there: a bifurcation can leave the branch smooth) shows as a change
        // of sign of det J. Bisection between the nodes locates it.
        const auto det_sign = [&](const OptimalPoint& at) {
            return kkt_matrix(p, at.currents, at.multipliers).partialPivLu().determinant() > 0 ? 1.0 : -1.0;
        };
        if (det_sign(point) != det_sign0) {
            double lo = out.nodes.empty() ? 0.0 : magnitudes[out.nodes.size() - 1], hi = target;
            OptimalPoint below = out.nodes.empty()
                                     ? OptimalPoint{start_force, start_currents, start_multipliers, 0}
                                     : out.nodes.back();
            while (hi - lo > 1e-10 * hi) {
                const double mid = 0.5 * (lo + hi);
                try {
                    const VectorXd dz = sensitivity(p, below, direction);
                    const OptimalPoint at = newton_correct(p, start_force + mid * direction,
                                                           below.currents + (mid - lo) * dz.head(s),
                                                           below.multipliers + (mid - lo) * dz.tail(k));
                    if (det_sign(at) == det_sign0) {
                        lo = mid;
                        below = at;
                    } else {
                        hi = mid;
                    }
                } catch (const PowerOptimalError&) {
                    hi = mid;  // singular to working precision: at the fold
                }
            }
            out.fold = Fold{0.5 * (lo + hi), direction};
            return out;
        }
        out.nodes.push_back(std::move(point));
    }
    return out;
}

}  // namespace

std::optional<SaturationPoint> saturation_along(const PowerOptimalProblem& p, const FluxMap& flux,
                                                const VectorXd& direction, const RayNodes& ray,
                                                const std::vector<double>& magnitudes) {
    const auto peak = [&](const VectorXd& currents, Eigen::Index* row) {
        return (flux.per_current * currents).cwiseAbs().maxCoeff(row);
    };
    const Eigen::Index s = p.set_count();
    for (std::size_t m = 1; m < ray.nodes.size(); ++m) {
        Eigen::Index row = 0;
        const double peak_hi = peak(ray.nodes[m].currents, &row);
        if (peak_hi < flux.saturation) continue;
        // The magnitude where the peak |B| reaches B_sat between the last node
        // below it and this one: regula falsi (Illinois) on peak/B_sat − 1,
        // each point predicted by the KKT sensitivity from the last point
        // below and corrected by Newton. The peak is smooth along the ray
        // except where two rows swap; bisection took about 40 corrections.
        OptimalPoint below = ray.nodes[m - 1];
        double below_at = magnitudes[m - 1];
        Eigen::Index dummy = 0;
        RootBracket bracket{magnitudes[m - 1], magnitudes[m], peak(below.currents, &dummy) / flux.saturation - 1,
                            peak_hi / flux.saturation - 1};
        const auto excess = [&](double mid) {
            const VectorXd dz = sensitivity(p, below, direction);
            const double ds = mid - below_at;
            OptimalPoint at = newton_correct(p, mid * direction, below.currents + ds * dz.head(s),
                                             below.multipliers + ds * dz.tail(p.dof_count()));
            Eigen::Index at_row = 0;
            const double value = peak(at.currents, &at_row) / flux.saturation - 1;
            if (value > 0) {
                row = at_row;
            } else {
                below = std::move(at);
                below_at = mid;
            }
            return value;
        };
        const auto never = [](double, double) { return false; };
        bracket = illinois_root(excess, bracket, 60, 1e-12 * magnitudes.back(), never);
        return SaturationPoint{bracket.hi, flux.names[static_cast<std::size_t>(row)]};
    }
    return std::nullopt;
}

}  // namespace ambc::solve

