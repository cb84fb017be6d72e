// The power-optimal inverse of one actuator, from its spec and nominal model:
// the problem in coil-set currents, the look-up table the header stores, the
// saturation limits and the power it costs, beside the paper's bias
// linearization (eq 28) where the actuator is the paper's 8-pole bearing.
#pragma once

#include <Eigen/Dense>

#include <optional>
#include <string>
#include <vector>

#include "ambc/interpolation.hpp"
#include "model/magnetic_model.hpp"
#include "solve/bias/fault_cases.hpp"
#include "solve/power_optimal/flux_limited_table.hpp"
#include "solve/nominal.hpp"
#include "solve/power_optimal/power_optimal.hpp"
#include "solve/power_optimal/power_optimal_table.hpp"

namespace ambc::solve {

// Pole currents from coil-set currents: I = set_to_pole · i (n × s).
Eigen::MatrixXd set_to_pole_matrix(const model::MagneticModel& model);

// Y_j = −(V S)' D_j (V S) with S = set_to_pole: F_j = i'Y_j i in set currents.
std::vector<Eigen::MatrixXd> set_force_matrices(const model::MagneticModel& model, const NominalModel& nominal);

// Bias scheme `linearization`: the bias column of the base case's bias
// linearization (pole currents c0·K·W_0, eq 28 at F = 0) in coil-set
// currents, scaled so that its largest entry is the spec's magnitude. It makes
// no force (W'X_jW has a zero [0, 0] entry, eq 27) and H has full rank (the
// [0, j] entries are 1/2), so eq 10-11 hold by construction; check_bias
// checks them anyway. Throws BiasError when the base case has no linearization.
Eigen::VectorXd linearization_bias(const model::MagneticModel& model, const LinearizationResult* linearization);

// The spec's bias, weighting and the force matrices. Throws
// PowerOptimalError for a bias scheme the actuator has no meaning for.
// `linearization` is needed for the `linearization` bias scheme only.
PowerOptimalProblem power_optimal_problem(const model::MagneticModel& model, const NominalModel& nominal,
                                          const LinearizationResult* linearization = nullptr);

// Pole and iron-segment flux densities per set current [T/A]; empty
// (saturation 0) when the spec gives no B_sat.
FluxMap flux_map(const model::MagneticModel& model, const NominalModel& nominal);

// The power paper's eq 28 for its 8-pole bearing: currents of the
// opposed-horseshoe bias linearization with flux half-way to saturation.
// Present only when the actuator is that bearing (8 equal poles 45° apart,
// one independent coil each, two dofs, B_sat given). The paper's pole 1 sits
// 22.5° above its x axis; an actuator whose pole 1 is elsewhere gets eq 28 in
// a frame turned to match (radial8's pole 1 at 0°: frame at −22.5°).
struct PaperBiasLinearization {
    double current_scale = 0;  // A per unit of nondimensional current (eq 2): g0·B_sat/(μ0·N)
    double force_scale = 0;    // N per unit of nondimensional force (eq 2): a·B_sat²/μ0
    double frame_angle = 0;    // rad: the eq-28 frame's x axis in actuator coordinates
    [[nodiscard]] Eigen::VectorXd currents(const Eigen::VectorXd& force) const;  // set currents [A]
};
std::optional<PaperBiasLinearization> paper_bias_linearization(const model::MagneticModel& model,
                                                               const NominalModel& nominal);

// Set-circuit resistances [ohm] (members in series), when the spec gives a coil resistance.
std::optional<Eigen::VectorXd> set_resistances(const model::MagneticModel& model);

// Power against force magnitude (power paper Figure 5), over the table's
// directions: cost i'Qi [A²] and, with a coil resistance, watts.
struct PowerLevel {
    double force = 0;
    double cost_min = 0, cost_max = 0;
    std::optional<double> watts_min, watts_max;
    std::optional<double> linearization_cost_min, linearization_cost_max;  // eq 28, when available
    std::optional<double> linearization_watts_min, linearization_watts_max;
};

// Force magnitude per direction where the flux first reaches B_sat.
struct DirectionalSaturation {
    double angle = 0;                           // rad; 0 or pi for one dof
    std::optional<double> power_optimal;        // nullopt: not within force_max
    std::string power_optimal_limit;            // which pole or iron segment
    std::optional<double> bias_linearization;   // eq 28, when available
    // Flux-limited mode (spec `flux_limited: true`): the capacity the
    // constrained continuation reaches, the rows held at B_sat there, and at
    // eq 28's reach in this direction the two costs i'Qi [A²].
    std::optional<double> flux_limited_capacity;
    std::vector<std::string> flux_limited_active;
    std::optional<double> flux_limited_cost_at_linearization_reach;
    std::optional<double> linearization_cost_at_its_reach;
};

struct PowerOptimalSolution {
    PowerOptimalProblem problem;
    PowerOptimalTable table;
    Eigen::MatrixXd independent_from_set;  // m × s: î = K_coils'·i over the coils that carry current (exact)
    std::vector<PowerLevel> power;
    std::vector<DirectionalSaturation> saturation;
    std::optional<PaperBiasLinearization> paper;
    std::optional<Eigen::VectorXd> resistances;
    // Eq 28's load capacity: the largest |f| every direction reaches within
    // B_sat, over 1440 directions (the table's directions may miss the worst one).
    std::optional<double> linearization_capacity;
    // Spec `flux_limited: true`: the flux-limited map as a second table, out
    // to the capacity of every direction.
    std::optional<FluxLimitedTable> flux_limited;
    // The independent check of the table (direct_minimisation.hpp) at about
    // sixteen nodes spread over it: the worst ‖i_direct − i_table‖/‖i_table‖.
    struct DirectCheck {
        int nodes = 0;
        double max_relative_difference = 0;
    } direct_check;
};

// Everything above for the spec's `inverse:`; throws SpecError pointing at it
// when the bias fails eq 10-11, a fold stops the continuation inside the
// force range, or the actuator has more than two dofs (no table layout yet).
PowerOptimalSolution solve_power_optimal(const model::MagneticModel& model, const NominalModel& nominal,
                                         const LinearizationResult* linearization = nullptr);

}  // namespace ambc::solve
