// The KKT matrix's factorisation with its singularity test (power paper
// eq 15): used wherever the continuation needs J⁻¹ or asks whether J is
// singular, and kept with each traced node for the table's derivatives.
#pragma once

#include <Eigen/Dense>

namespace ambc::solve {

// Below this equilibrated reciprocal condition number the KKT matrix is
// singular for every practical purpose: the continuation's slope dz/ds would
// carry no correct digit.
inline constexpr double fold_rcond = 1e-11;

// Row and column equilibration before judging singularity (J mixes amperes,
// newtons and multipliers, so its raw condition number says little), and the
// solve with the factors it made: one LU of M = R·J·C, J⁻¹ = C·M⁻¹·R.
class EquilibratedLu {
public:
    explicit EquilibratedLu(const Eigen::MatrixXd& j);
    [[nodiscard]] double rcond() const { return rcond_; }
    [[nodiscard]] Eigen::Index size() const { return row_.size(); }
    [[nodiscard]] Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
    // The sign of det J (the equilibration scales are positive): a change of
    // it along the branch is a singular point stepped over.
    [[nodiscard]] double determinant_sign() const { return lu_.determinant() > 0 ? 1.0 : -1.0; }

private:
    Eigen::VectorXd row_, col_;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
    double rcond_ = 0;
};

}  // namespace ambc::solve
