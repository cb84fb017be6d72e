// Eigenvalues of the dynamic models' state matrices, balanced and verified.
//
// A loop's state matrix mixes plant entries near 1e7 (amplifier gains over
// inductances) with controller coefficients near 1e-7: without balancing, an
// eigensolver's error of eps ||A|| moved the paper's slow thrust poles by
// 1.4 % and put twelve of thirteen poles of a loop with one more filter pole at
// exactly 0 (docs/report.md, "How the poles are computed").
//
// So every eigenvalue is computed twice on the balanced matrix D^-1 P A P' D
// (LAPACK's dgebal: a permutation and a diagonal scaling by powers of two, so
// that the balanced matrix is exact, and an eigenvalue's sensitivity to the
// rounding of A's own entries is eps ||D^-1 A D|| κ, not eps ||A|| κ):
//  * by LAPACK's dgeev in double precision: the values reported;
//  * by Eigen's real Schur solver in long double (64-bit mantissa, 2048 times
//    the precision), a second implementation at a higher precision.
// Their difference estimates the error of the double result (the long double
// one is ~2000 times closer to the truth when the two are paired right); a
// cluster or a repeated eigenvalue, whose computed values scatter by eps^(1/k),
// shows up as a large difference, never as a false agreement of both.
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <string>
#include <vector>

namespace ambc::solve {

struct VerifiedEigenvalues {
    // Sorted by real part, then imaginary part; a complex pair's members are
    // exact conjugates; an imaginary part within its error estimate is 0.
    std::vector<std::complex<double>> values;
    // Per value: |λ_LAPACK − λ_long double| (0 where both agree to the last bit).
    std::vector<double> error;
    double balanced_norm = 0.0;  // ||D^-1 P A P' D||_1
    bool finite = true;          // false: A has an entry that is not finite (values empty)
    // Every error within relative_tolerance |λ| + absolute_floor ||A_bal||.
    bool accurate = true;
    std::size_t worst = 0;  // the value whose error is largest against its allowance
    [[nodiscard]] double allowance(std::size_t i) const;
    // For models without a verdict (the actuator, the plant): a value whose
    // modulus is within its error is 0 (the rotor's double integrator along a
    // dof without negative stiffness is a Jordan block at 0, whose computed
    // values scatter by sqrt(eps ||A||)); the others as they are.
    [[nodiscard]] std::vector<std::complex<double>> values_zeroed() const;
    // Every value within its allowance, or within its error of 0 (values_zeroed).
    [[nodiscard]] bool accurate_or_zero() const;
    double relative_tolerance = 0.0, absolute_floor = 0.0;
};

// The accuracy every reported pole is held to: 1e-8 of its modulus, plus
// 1e-13 of the balanced matrix's norm for a pole at or near 0.
constexpr double pole_relative_tolerance = 1e-8;
constexpr double pole_absolute_floor = 1e-13;

VerifiedEigenvalues verified_eigenvalues(const Eigen::MatrixXd& A, double relative_tolerance = pole_relative_tolerance,
                                         double absolute_floor = pole_absolute_floor);

// LAPACK's balanced dgeev alone (no second solve), sorted as above: for the
// many solves of a gain sweep whose outcome is only a yes/no of stability.
// Empty for a matrix with a non-finite entry.
std::vector<std::complex<double>> balanced_eigenvalues(const Eigen::MatrixXd& A);

// "-4.176", "-68.55+644.3j" with `digits` significant digits.
std::string complex_text(std::complex<double> v, int digits = 4);

}  // namespace ambc::solve
