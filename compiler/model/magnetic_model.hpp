// The symbolic actuator model: flux, energy and force as exact functions of the
// independent coil currents Î and the rotor position q.
//
// Bias paper §2: R(q)Φ = N I (eq 5), B = A⁻¹R⁻¹N I = V I (eq 9), I = K Î
// (eq 15), E = B'D(q)B (eq 12), F_j = -∂E/∂q_j at constant flux
// = -Î'K'V'D_jVKÎ = Î'X_jÎ (eq 13, 16).
//
// V is never found by inverting R. All poles of one circuit share one stator
// node and one rotor node (the ideal circuit; iron, when the spec gives its
// permeability, lumped in series with each gap), so with permeances
// P_k = μ0 A_k/g_k (in general μ0/ρ_k, model/pole_path.hpp) the node potential
// is u = Σ P_k N_k I_k / Σ P_k and B_j = P_j (N_j I_j − u)/A_j: V(q) in
// closed form, O(n²) entries, each O(n).
// That is what lets 32 poles derive in milliseconds where GiNaC's general
// inverse of R needs 30 s for 8.
//
// Sign reading of D_j: the true derivative of D(q) = diag(g_j A_j/(2μ0)). For
// g = g0 − x cos θ this is −A cos θ/(2μ0), the opposite of eq 14 as printed;
// eq 57 and the numbers of eq 22-23 follow the true derivative, and so does
// this model (a pole pulls the rotor towards itself).
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "ir/actuator.hpp"
#include "model/coil_basis.hpp"

namespace ambc::model {

struct MagneticModel {
    ir::Actuator actuator;  // the IR this model was derived from (its symbols are the model's)
    CoilBasis coils;

    std::size_t pole_count = 0;  // n
    std::size_t current_count = 0;  // m: independent currents Î, the columns of K
    std::size_t dof_count = 0;   // p

    std::vector<GiNaC::realsymbol> currents;  // Î, named ambc_current_1 ... ambc_current_m
    std::vector<GiNaC::ex> position;          // the dof symbols, in dof order
    GiNaC::exmap nominal;                     // dof symbol -> nominal value

    std::vector<GiNaC::ex> gaps;                       // g_j(q)
    std::vector<std::vector<GiNaC::ex>> gap_gradient;  // [dof][pole] ∂g_j/∂q_k
    std::vector<GiNaC::ex> energy_diagonal;            // D(q)_jj = g_j A_j / (2 μ0)     (eq 12)
    std::vector<std::vector<GiNaC::ex>> energy_diagonal_gradient;  // [dof][pole] (D_k)_jj (eq 13)
    GiNaC::matrix V;  // n x n, V(q) (eq 9)

    std::vector<GiNaC::ex> pole_currents;  // I = K Î
    std::vector<GiNaC::ex> flux;           // B(Î, q), one per pole (eq 9)
    GiNaC::ex energy;                      // E(Î, q) (eq 11)
    std::vector<GiNaC::ex> force;          // F(Î, q), one per dof (eq 13)

    // X_j(q) = −K'V'D_jVK (eq 16), built on demand: m×m per dof.
    [[nodiscard]] std::vector<GiNaC::matrix> force_matrices() const;
};

MagneticModel derive(const ir::Actuator& actuator);

// ∂e/∂q, the same expression as e.diff(q), without GiNaC's product rule over
// factors free of q: mul::derivative builds, evaluates and discards a zero
// term for each of them (for a sqrt(2) with a perfect-square test), which made
// the gap gradients a large part of derive().
GiNaC::ex derivative(const GiNaC::ex& e, const GiNaC::symbol& q);

}  // namespace ambc::model
