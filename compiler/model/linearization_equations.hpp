// The equations of bias linearization, derived: eq 27, W'X_jW = M_j, as the
// residual Ψ of the Appendix (eq 69-73) and its Jacobian, for any number of
// coils m and dofs p.
//
// The unknowns are W's entries (m x (p+1), bias column first) and the force
// matrices enter as symbols too, one per entry of the upper triangle of each
// X_j (X_j is symmetric, eq 16). So one derivation serves every failure case
// with m coils (the solver binds the numbers of that case) and the emitted
// firmware solver (whose text reads the header's X_coil table).
//
// Reading taken of eq 69: the paper writes the p = 2 system as Ψ(I)I = b with
// the equations stacked by hand; here the residual holds, dof by dof, the
// upper triangle of W'X_jW − M_j row by row ((0,0), (0,1), …, (p,p)), which is
// the same set of p(p+1)(p+2)/2 equations in a fixed order, and the Jacobian
// is its exact derivative (GiNaC's diff), so no entry is written by hand.
#pragma once

#include <ginac/ginac.h>

#include <cstddef>
#include <string>
#include <vector>

namespace ambc::model {

struct LinearizationEquations {
    std::size_t coils = 0;  // m
    std::size_t dofs = 0;   // p; W has p + 1 columns

    // vec(W), column-major: unknowns[c * m + r] is W(r, c), named w_<r>_<c>.
    std::vector<GiNaC::realsymbol> unknowns;
    // The upper triangle of each X_j: force_symbols[j][index(s, t)] for s <= t,
    // named X_<j>_<s>_<t>; x(j, s, t) reads it for any order of s and t.
    std::vector<std::vector<GiNaC::realsymbol>> force_symbols;

    // Ψ: p(p+1)(p+2)/2 entries, quadratic in the unknowns, linear in X.
    std::vector<GiNaC::ex> residual;
    // ∂Ψ/∂vec(W): residual.size() rows of unknowns.size() entries (eq 69).
    std::vector<std::vector<GiNaC::ex>> jacobian;

    [[nodiscard]] std::size_t force_index(std::size_t s, std::size_t t) const;  // position in force_symbols[j]
    [[nodiscard]] const GiNaC::realsymbol& x(std::size_t j, std::size_t s, std::size_t t) const;
    [[nodiscard]] const GiNaC::realsymbol& w(std::size_t row, std::size_t column) const;
};

LinearizationEquations derive_linearization_equations(std::size_t coils, std::size_t dofs);

}  // namespace ambc::model
