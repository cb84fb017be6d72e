// The power-optimal look-up table (power paper §3): its layout, which the
// builder, the compiler's reference look-up, the check and the report all
// read through one node accessor, and its accuracy check. The look-up itself
// is the runtime's (ambc/interpolation.hpp), as the emitted header runs it.
#pragma once

#include <Eigen/Dense>

#include <vector>

#include "ambc/interpolation.hpp"
#include "solve/power_optimal/power_optimal.hpp"

namespace ambc::solve {

// Table layout, shared by the emitter and the tests.
//  Two dofs: a polar grid, uniform in the diamond angle D ∈ [0, 4) (quadrant
//  plus |y|/(|x|+|y|) or its mirror: one division at run time instead of
//  atan2). Angle a = 0..A−1 at D_a = 4a/A (A divisible by 4, so no cell
//  spans two quadrants and θ(D) is smooth in every cell), magnitude
//  m = 0..M−1 at s_m = m·h, h = force_max/(M−1). Node (a, m) holds four
//  vectors of set currents, each scaled to amperes per cell:
//  i, h·∂i/∂s, ΔD·∂i/∂D, h·ΔD·∂²i/∂s∂D (ΔD = 4/A, ∂/∂D = dθ/dD·∂/∂θ): the
//  data of bicubic Hermite interpolation, exact derivatives from the KKT system.
//  One dof: a line. Node m = 0..2M−2 at f_m = −force_max + m·h holds
//  i and h·di/df.
struct PowerOptimalTable {
    Eigen::Index set_count = 0;
    Eigen::Index dof_count = 0;
    double force_max = 0;
    int angles = 0;      // two dofs only
    int magnitudes = 0;  // M
    std::vector<double> values;  // flattened as described above, sets fastest
    double max_residual = 0;     // worst relative residual of eq 14 over the nodes
    // Dense check of the interpolant (check_interpolation): worst |F(i(f)) − f|
    // over force_max, on a grid of `interpolation_samples` forces between the nodes.
    double max_force_error = 0;
    int interpolation_samples = 0;

    // The layout above, for every reader and writer but the runtime's kernel
    // (which interpolate_table calls on `values` as they stand): build_table
    // writes through vector(), the report and the power levels read through it.
    [[nodiscard]] std::size_t vectors_per_node() const { return dof_count == 2 ? 4 : 2; }
    [[nodiscard]] std::size_t node_count() const;  // A·M, or 2M − 1 for one dof
    [[nodiscard]] double step() const { return force_max / (magnitudes - 1); }  // h
    // The node at magnitude index m towards direction d: two dofs, angle a = d;
    // one dof, d = 0 for f ≥ 0 and d = 1 for f ≤ 0.
    [[nodiscard]] std::size_t node(std::size_t direction, int magnitude) const;
    [[nodiscard]] Eigen::VectorXd force_at(std::size_t node) const;
    // Vector `which` of a node: 0 the set currents, then the scaled derivatives.
    [[nodiscard]] Eigen::Map<const Eigen::VectorXd> vector(std::size_t node, std::size_t which = 0) const;
    [[nodiscard]] Eigen::Map<Eigen::VectorXd> vector(std::size_t node, std::size_t which = 0);
};

// The accuracy bound on the emitted table: the force of the
// interpolated currents within 0.1% of force_max of the force asked for.
inline constexpr double table_force_tolerance = 1e-3;

// Samples the interpolant `per_cell` times per cell and direction (cell
// interiors and edges, never only nodes) and records the worst force error in
// the table; throws PowerOptimalError naming the force when it exceeds
// table_force_tolerance, so no table out of its accuracy is emitted.
void check_interpolation(const PowerOptimalProblem& problem, PowerOptimalTable& table, int per_cell = 4);

// D(y, x) in [0, 4) (the runtime's, which the emitted look-ups use) and its
// inverse θ(D) (with dθ/dD when asked).
inline double diamond_angle(double y, double x) { return ambc::detail::diamond_angle(y, x); }
double angle_of_diamond(double diamond, double* dtheta_ddiamond);

PowerOptimalTable build_table(const PowerOptimalProblem& problem, double force_max, int angles, int magnitudes);

// Evaluates the table as the emitted header does (double precision): the
// compiler's own reference for the round trip.
Eigen::VectorXd interpolate_table(const PowerOptimalTable& table, const Eigen::VectorXd& force);

}  // namespace ambc::solve
