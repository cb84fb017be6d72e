// The optimality conditions of the power-optimal inverse, once: the residual
// and Jacobian of eq 14 (with the flux rows the flux-limited map holds at
// B_sat, when there are any), the one equilibrated LU that judges the KKT
// matrix singular, and the one Newton iteration every corrector runs. The
// continuation (continuation.cpp) and the flux-limited trace
// (flux_limited_trace.cpp) differ only in the settings they pass.
#pragma once

#include <Eigen/Dense>

#include <functional>
#include <optional>
#include <limits>
#include <string>
#include <vector>

#include "solve/power_optimal/power_optimal.hpp"

namespace ambc::solve {

// Largest |entry| over the Y_j: the scale of a force per A².
double y_norm(const PowerOptimalProblem& problem);
// max(‖i‖∞, ‖i_o‖∞): the scale of a current.
double current_scale(const PowerOptimalProblem& problem, const Eigen::VectorXd& currents);
// "(fx 12.5, fy -3)": a force for messages.
std::string direction_text(const PowerOptimalProblem& problem, const Eigen::VectorXd& force, int digits = 4);

// The conditions at z = (i, λ, μ) for the force f: with `active` empty (and
// `flux` unused) the unconstrained eq 14,
//   r = [ Q(i − i_o) + Σ_j λ_j Y_j i ;  i'Y_j i − f_j ],
// and with rows held at σ_r·B_sat also their terms μ_r Φ_r' in the
// stationarity rows and the rows Φ_r i − σ_r B_sat. The Jacobian is the KKT
// matrix of eq 15 bordered by the held rows. Either output may be null.
struct KktConditions {
    const PowerOptimalProblem& problem;
    const FluxMap* flux = nullptr;
    const std::vector<FluxLimit>& active;

    void evaluate(const Eigen::VectorXd& force, const Eigen::VectorXd& z, Eigen::VectorXd* residual,
                  Eigen::MatrixXd* jacobian) const;
};

// How a Newton step solves J·step = r.
enum class KktSolve {
    lu,               // refuse J when EquilibratedLu says singular, then partial-pivot LU of J itself
    equilibrated_lu,  // refuse as above, and solve with the equilibrated factors
    least_squares,    // complete orthogonal decomposition, never refused: at a fold, where J is turning singular
};

// When the iteration stops. The measure of a point is settings.measure(r, z).
struct KktNewtonSettings {
    int max_iterations = 40;
    KktSolve solve = KktSolve::equilibrated_lu;
    std::function<double(const Eigen::VectorXd& residual, const Eigen::VectorXd& z)> measure;
    double stop_at = -std::numeric_limits<double>::infinity();  // no step from a point measuring at most this
    double converged_below = -std::numeric_limits<double>::infinity();  // done right after a step below this
    // A step that does not lower the measure is not taken (and ends the
    // iteration) once the measure is below this.
    double only_improving_below = -std::numeric_limits<double>::infinity();
    // > 0: from the third step on, a step that leaves more than this fraction
    // of the measure ends the iteration, unconverged unless the measure is
    // already at most accept_at_most (past a fold Newton stalls).
    double stall_ratio = 0;
    double accept_at_most = -std::numeric_limits<double>::infinity();  // converged at the end when the measure is at most this
    // The chord method: every step solves with these factors of J (taken at
    // another point, usually the one the prediction left), and J is neither
    // evaluated nor factored; `solve` is then unused.
    const EquilibratedLu* chord = nullptr;
};

enum class KktNewtonOutcome { converged, singular, not_converged };
struct KktNewtonResult {
    KktNewtonOutcome outcome = KktNewtonOutcome::not_converged;
    double measure = 0;  // of the point z holds on return
};

// The unconstrained conditions' derivatives along the force with a
// factorisation of J already at hand (power_optimal.hpp has the ones that
// factor J themselves): J dz = (0, df), and d²z/(da db) as second_sensitivity.
Eigen::VectorXd sensitivity(const EquilibratedLu& lu, const Eigen::VectorXd& df);
Eigen::VectorXd second_sensitivity(const PowerOptimalProblem& problem, const EquilibratedLu& lu,
                                   const Eigen::VectorXd& za, const Eigen::VectorXd& zb, const Eigen::VectorXd& db_rhs);

// Newton on eq 14 at `force` from z = (i, λ) with one factorisation of J kept
// throughout (the chord method): from a prediction close to the branch it
// reaches newton_correct's tolerance with back-substitutions only. nullopt
// when it has not within 12 steps (the caller then takes full Newton steps).
std::optional<OptimalPoint> chord_correct(const PowerOptimalProblem& problem, const EquilibratedLu& lu,
                                          const Eigen::VectorXd& force, const Eigen::VectorXd& z);

// Newton on the conditions from z, in place.
KktNewtonResult kkt_newton(const KktConditions& conditions, const Eigen::VectorXd& force, Eigen::VectorXd& z,
                           const KktNewtonSettings& settings);

}  // namespace ambc::solve
