// Linearizing matrices W of eq 27, W'X_jW = M_j (j = 1..p), found by the
// Newton-like iteration of the Appendix (eq 69-73) for any number of dofs p.
//
// The unknowns are vec(W) (column-major: bias column first, then one control
// column per dof). The residual holds the upper triangle of W'X_jW - M_j for
// every j, p(p+1)(p+2)/2 equations; eq 69 is its Jacobian (there written as
// Ψ(I)I = b for p = 2). Each step is the minimum-norm least-squares step of
// eq 72 (a complete orthogonal decomposition, so a rank-deficient Jacobian,
// which eq 27's solution manifold always gives, is no problem), damped as in
// eq 73 by halving Δ until the residual falls.
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <optional>
#include <vector>

namespace ambc::solve {

// eq 27 holds "to 1e-10 relative": |W'X_jW - M_j| against M's entries of 1/2.
inline constexpr double eq27_tolerance = 0.5e-10;

// M_j of eq 27: zero but for 1/2 at [0, j+1] and [j+1, 0].
Eigen::MatrixXd separation_matrix(std::size_t p, std::size_t j);

// max_j max |W'X_jW - M_j|: the `residual` of the report.
double eq27_residual(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W);

Eigen::VectorXd eq27_residual_vector(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W);
// d residual / d vec(W), the matrix of eq 69.
Eigen::MatrixXd eq27_jacobian(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W);

struct NewtonResult {
    Eigen::MatrixXd W;
    double residual = 0;  // eq27_residual at the end
    int iterations = 0;
    bool converged = false;  // residual <= eq27_tolerance
};

NewtonResult newton_solve(const std::vector<Eigen::MatrixXd>& X, Eigen::MatrixXd W, int max_iterations = 200);

// Counting argument: constraints of eq 27 against unknowns less the scaling
// freedom of ζ (eq 41: bias column times s, control columns over s).
struct ConstraintCount {
    std::size_t constraints = 0;
    std::size_t unknowns = 0;
};
ConstraintCount eq27_count(std::size_t m, std::size_t p);

// Many starts from one seeded generator (the same on every platform: it uses
// only the raw 64-bit output of std::mt19937_64). Returns every converged W.
std::vector<Eigen::MatrixXd> multistart(const std::vector<Eigen::MatrixXd>& X, int starts, std::uint64_t seed);

// Exact transfer (eq 49-50): Ŵ with V K_to Ŵ = V I_from, where I_from are the
// pole currents (n x (p+1)) of a known solution. Returns nothing when eq 49
// has no exact solution (relative misfit above 1e-10).
std::optional<Eigen::MatrixXd> exact_transfer(const Eigen::MatrixXd& V, const Eigen::MatrixXd& K_to,
                                              const Eigen::MatrixXd& pole_currents_from);

// Rescales the control columns so that W'X_jW has the M_j structure of eq 27
// when it has it up to an invertible map of the forces (what a symmetry image
// or a transfer between bases gives): W <- [w0, W_f G^-1], G_kl = 2 (W'X_kW)[0,l+1].
std::optional<Eigen::MatrixXd> normalise_force_columns(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W);

}  // namespace ambc::solve
