// The power-optimal inverse (Meeker & Maslen, power paper §3): for each force
// f the coil-set currents i minimising (i − i_o)'Q(i − i_o) subject to
// i'Y_j i = f_j, j = 1..k, traced by continuation from f = 0 (i = i_o, λ = 0).
//
// Optimality (eq 14, with H'λ as meant):
//   r(i, λ) = [ Q(i − i_o) + Σ_j λ_j Y_j i ;  i'Y_j i − f_j ] = 0
// and its Jacobian, the KKT matrix of eq 15 (rows of the constraint block
// carry the factor 2 of d(i'Yi) = 2 i'Y di):
//   J = [ Q + Σ λ_j Y_j   Y_1 i … Y_k i ;  2 i'Y_1 … 2 i'Y_k   0 ].
// Along a ray f = s·u the continuation ODE is J dz/ds = (0, u). Quadratic
// predictor steps from its slope and curvature, corrected by Newton on r = 0,
// follow it (CVODE takes over where the branch turns too fast for them), so
// each stored point is a KKT point to round-off, not to an integrator's rtol.
//
// Units are the model's: amperes, newtons (N·m for rotations), Y_j in N/A².
#pragma once

#include <Eigen/Dense>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "solve/power_optimal/equilibrated_lu.hpp"

namespace ambc::solve {

// A bias that cannot avoid slew-rate limiting (eq 10-11), a fold, a failed
// solve: what the user reads, with the force where it happened.
class PowerOptimalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The bias itself is at fault: reported at the spec's `bias`.
class BiasError : public PowerOptimalError {
public:
    using PowerOptimalError::PowerOptimalError;
};

struct PowerOptimalProblem {
    std::vector<Eigen::MatrixXd> Y;  // k symmetric matrices, s × s: F_j = i'Y_j i
    Eigen::MatrixXd Q;               // s × s, symmetric positive definite
    Eigen::VectorXd bias;            // i_o, s
    std::vector<std::string> force_names;  // for messages: one per dof

    [[nodiscard]] Eigen::Index set_count() const { return bias.size(); }
    [[nodiscard]] Eigen::Index dof_count() const { return static_cast<Eigen::Index>(Y.size()); }
};

// Throws PowerOptimalError unless i_o'Y_j i_o = 0 for all j (eq 10) and
// H[i_o] = [i_o'Y_1; …; i_o'Y_k] has rank k (eq 11), both judged relative to
// the size of Y and i_o. Also checks Q.
void check_bias(const PowerOptimalProblem& problem);

struct OptimalPoint {
    Eigen::VectorXd force;        // k
    Eigen::VectorXd currents;     // i, s
    Eigen::VectorXd multipliers;  // λ, k
    double residual = 0;          // max |r| after Newton, relative (see relative_residual)
};

// Residual of (14) scaled to be dimensionless: the stationarity rows by
// ‖Q‖·max(‖i‖, ‖i_o‖), the force rows by max(‖f‖, ‖Y‖·‖i_o‖²).
double relative_residual(const PowerOptimalProblem& problem, const Eigen::VectorXd& force,
                         const Eigen::VectorXd& currents, const Eigen::VectorXd& multipliers);

// The KKT matrix J of eq 15 at (i, λ).
Eigen::MatrixXd kkt_matrix(const PowerOptimalProblem& problem, const Eigen::VectorXd& currents,
                           const Eigen::VectorXd& multipliers);

// Newton on (14) at force f from (i, λ). Throws PowerOptimalError when it does
// not reach a relative residual of 1e-12 (a singular KKT matrix included).
OptimalPoint newton_correct(const PowerOptimalProblem& problem, const Eigen::VectorXd& force,
                            const Eigen::VectorXd& currents, const Eigen::VectorXd& multipliers);

// Derivatives of the optimal point with respect to the force: solves
// J dz = (0, df). Returns (di, dλ) stacked.
Eigen::VectorXd sensitivity(const PowerOptimalProblem& problem, const OptimalPoint& at, const Eigen::VectorXd& df);

// Second derivative along two force directions a and b: d²z/(da db) from the
// derivative of J·z_a = (0, a) along b (J's entries are linear in z).
Eigen::VectorXd second_sensitivity(const PowerOptimalProblem& problem, const OptimalPoint& at,
                                   const Eigen::VectorXd& za, const Eigen::VectorXd& zb, const Eigen::VectorXd& db_rhs);

// Where the continuation could not go on: the KKT matrix turned singular.
struct Fold {
    double magnitude = 0;  // |f| along the ray where J became singular
    Eigen::VectorXd direction;
};

struct RayNodes {
    std::vector<OptimalPoint> nodes;  // at the requested magnitudes, Newton-corrected
    std::vector<EquilibratedLu> factors;  // J of eq 15 at each node, factored (its derivatives cost a solve each)
    std::optional<Fold> fold;         // set when the ray stopped early: nodes holds those before it
};

// Follows eq 15 along f = s·direction from s = 0 by predictor-corrector steps
// (CVODE, Adams, rtol 1e-10, where the branch turns too fast for them; see
// continuation.cpp) and corrects each node at s = magnitudes[m] (ascending,
// ≥ 0) with Newton to a relative residual of 1e-14.
RayNodes trace_ray(const PowerOptimalProblem& problem, const Eigen::VectorXd& direction,
                   const std::vector<double>& magnitudes);

// Continues an optimal point along the straight force path from `from.force`
// to `to` with the same ODE (no Newton on the way; Newton at the end). Used to
// check path independence (Bryson and Ho): any path from f = 0 gives the same
// currents as the ray.
OptimalPoint continue_along(const PowerOptimalProblem& problem, const OptimalPoint& from, const Eigen::VectorXd& to);

// Physical flux densities along a table: B = flux_map · i for the poles, and
// iron segments (back iron and journal) as flux_map rows too [T per A].
struct FluxMap {
    Eigen::MatrixXd per_current;     // rows: poles first, then iron segments; columns: sets
    std::vector<std::string> names;  // "pole 3", "back iron 2-3", ...
    double saturation = 0;           // B_sat [T]
};

// The smallest |f| along `direction` at which any row of the flux map reaches
// B_sat, found between table nodes by regula falsi (Illinois) on Newton-corrected points;
// nullopt when nothing saturates up to the last node. `which` names the row.
struct SaturationPoint {
    double magnitude = 0;
    std::string which;
};
std::optional<SaturationPoint> saturation_along(const PowerOptimalProblem& problem, const FluxMap& flux,
                                                const Eigen::VectorXd& direction, const RayNodes& ray,
                                                const std::vector<double>& magnitudes);

}  // namespace ambc::solve

namespace ambc::solve {

// Beyond the paper: the power-optimal map with the flux limits |B_r| ≤ B_sat
// (every pole and iron segment of the flux map) as inequality constraints.
// Along a ray the continuation runs as before until a row reaches B_sat, then
// goes on with that row held at ±B_sat (an equality with its own multiplier),
// releasing it where its multiplier changes sign (both events placed inside
// the step), until the constrained KKT matrix turns singular with the force
// and held-row gradients dependent: the largest force this direction reaches
// within B_sat. Where the branch of minima ends short of that (a released row
// would cross B_sat at once, or a fold with independent gradients), the trace
// lands on another branch by the direct minimisation and goes on there: the
// map then jumps. Predictor (the KKT sensitivity) and Newton corrector in
// small steps, so every point is a KKT point of the constrained problem.
struct FluxLimit {
    Eigen::Index row = 0;  // into FluxMap::per_current
    double sign = 1;       // held at sign·B_sat
};

// One point of the constrained map: a KKT point of the flux-limited problem
// with its active set and multipliers (λ for the forces, μ for the held rows).
struct FluxLimitedPoint {
    double magnitude = 0;
    Eigen::VectorXd currents;
    Eigen::VectorXd multipliers;
    Eigen::VectorXd flux_multipliers;
    std::vector<FluxLimit> active;
};

struct FluxLimitedRay {
    std::vector<double> magnitudes;           // where points were taken
    std::vector<Eigen::VectorXd> currents;    // at those magnitudes
    double capacity = 0;                      // |f| where the continuation stopped
    std::vector<std::string> active_at_end;   // rows held at B_sat there
    double max_flux_ratio = 0;                // max |B|/B_sat over all points (≤ 1 + 1e-9)
    // With `stops`: the points at those magnitudes (those below the capacity),
    // each Newton-corrected once more on its own active set; and the last point.
    std::vector<FluxLimitedPoint> stop_points;
    FluxLimitedPoint end;
    // Where a branch of minima ended inside the feasible set and the trace
    // landed on another: the currents jump there (by relative_change of
    // their norm), which no table in |f| can follow.
    struct BranchJump {
        double magnitude = 0;
        double relative_change = 0;
    };
    std::vector<BranchJump> branch_jumps;
};
// `stops` (ascending) are magnitudes the continuation lands on exactly.
FluxLimitedRay trace_flux_limited(const PowerOptimalProblem& problem, const FluxMap& flux,
                                  const Eigen::VectorXd& direction, double force_limit, int steps,
                                  const std::vector<double>& stops = {});

// Relative residual of the constrained optimality conditions at a point
// (stationarity scaled by ‖Q‖·max(‖i‖, ‖i_o‖), forces as relative_residual,
// held rows by B_sat), and whether the multipliers have the signs of a
// minimum (μ_r σ_r ≥ 0 up to round-off).
struct FluxLimitedCheck {
    double residual = 0;
    double max_flux_ratio = 0;  // max |B|/B_sat over every row
    bool multiplier_signs = true;
};
FluxLimitedCheck check_flux_limited_point(const PowerOptimalProblem& problem, const FluxMap& flux,
                                          const Eigen::VectorXd& force, const FluxLimitedPoint& point);

}  // namespace ambc::solve
