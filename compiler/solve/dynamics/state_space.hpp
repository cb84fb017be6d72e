// Linear time-invariant models as the solvers use them: rational transfer
// functions, state spaces (continuous and sampled), and the few operations
// on them every stage shares (realisation, zero-order hold, Tustin, poles,
// frequency response), and the polynomial helpers the actuator model is
// assembled with (dynamics.cpp).
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <string>
#include <vector>

#include "ir/control.hpp"

namespace ambc::solve {

// Coefficients in ascending powers of s.
struct Rational {
    std::vector<double> numerator;
    std::vector<double> denominator;
    [[nodiscard]] std::complex<double> operator()(std::complex<double> s) const;
};

Rational to_rational(const ir::TransferFunction& tf);

struct StateSpace {
    Eigen::MatrixXd A, B, C, D;
    std::vector<std::string> states, inputs, outputs;
};

struct DiscreteStateSpace {
    Eigen::MatrixXd A, B, C, D;  // x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] (zero-order hold)
    double sample_time = 0.0;    // [s]
    // (A − I)/T, the delta-operator form, computed without the cancellation
    // of A − I: at a fast sample rate A is I to within a few ulps, and the
    // poles' distance from z = 1, all the information there is, would be lost
    // (sample_rate 1e12 made a stable loop "UNSTABLE").
    Eigen::MatrixXd delta;
};

// Observer canonical realisation of a proper SISO transfer function (of s, or
// of z: the realisation does not depend on the variable).
StateSpace realise(const Rational& tf);

// One output, several inputs over one common denominator (ascending
// coefficients, any leading coefficient): y = Σ_i (numerators_i / denominator) u_i,
// in observer canonical form (observable; controllable unless every numerator
// vanishes at a root of the denominator).
StateSpace realise_common(const std::vector<double>& denominator, const std::vector<std::vector<double>>& numerators);

// Zero-order hold: exp([A B; 0 0] T) (Padé, scaling and squaring); delta =
// A Γ/T with Γ = ∫_0^T exp(A τ) dτ from the same exponential (exp([A I; 0 0] T)).
DiscreteStateSpace discretise(const StateSpace& continuous, double sample_time);

// Tustin (bilinear) s = (2/T)(z − 1)/(z + 1), without prewarping; delta = M⁻¹ A
// with M = I − A T/2.
DiscreteStateSpace tustin(const StateSpace& continuous, double sample_time);

// Eigenvalues by LAPACK's balanced solver, sorted by real part then imaginary
// part (unverified: solve/dynamics/eigenvalues.hpp verifies the ones reported).
std::vector<std::complex<double>> poles(const Eigen::MatrixXd& A);

// C (sI − A)⁻¹ B + D at one s (for a sampled model, pass z as s).
Eigen::MatrixXcd frequency_response(const StateSpace& model, std::complex<double> s);
Eigen::MatrixXcd frequency_response(const DiscreteStateSpace& model, std::complex<double> z);

// Polynomials as ascending coefficient vectors.
std::vector<double> polynomial_product(const std::vector<double>& a, const std::vector<double>& b);
std::complex<double> polynomial_at(const std::vector<double>& coefficients, std::complex<double> s);
// Numerator and denominator divided by the denominator's leading coefficient
// (trailing zero coefficients dropped first); the numerator padded to its length.
Rational monic(Rational r);
// Equal coefficients to 1e-12 of the largest of a.
bool same_polynomial(const std::vector<double>& a, const std::vector<double>& b);

// Observer canonical form of a multi-input, single-output system with one
// common denominator: y = Σ_i (n_i / d) u_i.
struct MisoRealisation {
    Eigen::MatrixXd A;  // n x n
    Eigen::MatrixXd B;  // n x inputs
    Eigen::RowVectorXd C;
    Eigen::RowVectorXd D;
};
MisoRealisation realise_miso(const std::vector<double>& monic_denominator, const std::vector<std::vector<double>>& numerators);
StateSpace state_space_of(const MisoRealisation& miso);

// `copies` copies of block along the diagonal.
Eigen::MatrixXd block_diagonal(const Eigen::MatrixXd& block, Eigen::Index copies);

// Zeroes round-off where the exact entry is 0 (see state_space.cpp for the scale).
void zero_round_off(Eigen::MatrixXd& m);

}  // namespace ambc::solve
