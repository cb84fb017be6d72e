// The flux path of one pole in series: its gap, widened by fringing, and the
// iron it crosses when that iron is not ideal (issue 16).
//
// All in units of 1/mu0 (so that the ideal circuit's permeance is A/g):
//   rho_gap,j(g)  = g / A_eff,j(g)
//   A_eff,j(g)    = A_j (1 + k g/w_j)(1 + k g/l_j)      fringing (k = 0: A_j)
//   rho_iron,j    = l_fe,j / (mu_r A_fe,j)               iron.permeability
//   P_j(g)        = 1 / (rho_gap,j + rho_iron,j)         the pole's permeance / mu0
// The fringing form is the usual one for a rectangular face w x l (Roters'
// "each edge widened by a fraction of the gap"; k = 1 is (w+g)(l+g), the
// common first estimate, and `ambc fem` fits k to the finite-element model).
// The iron is lumped with each pole: for a horseshoe (two poles, one loop)
// this is exact, the loop's iron split between its two poles; for a ring it
// neglects the redistribution of flux by the back iron's and journal's own
// reluctance, which couples neighbouring poles.
//
// With these, the closed-form node potential of magnetic_model.hpp holds
// unchanged with P_j in place of A_j/g_j: the iron is in series with each
// gap, so all poles of a circuit still meet at one stator and one rotor node.
#pragma once

#include <ginac/ginac.h>

#include <utility>
#include <vector>

#include "ir/actuator.hpp"

namespace ambc::model {

// True when the spec gives no finite permeability and no fringing: the papers'
// circuit, whose expressions are built exactly as before issue 16 (golden files).
bool ideal_pole_paths(const ir::Actuator& actuator);

// rho_gap,j at gap `gap` (the pole's gap expression, or a symbol standing for it).
GiNaC::ex gap_reluctance(const ir::Actuator& actuator, std::size_t pole, const GiNaC::ex& gap);
// rho_iron,j (0 for ideal iron).
GiNaC::ex iron_reluctance(const ir::Actuator& actuator, std::size_t pole);
// P_j = 1/(rho_gap,j + rho_iron,j).
GiNaC::ex pole_permeance(const ir::Actuator& actuator, std::size_t pole, const GiNaC::ex& gap);

// The pairs of neighbouring poles a slot's leakage joins (ir::Leakage): each
// two consecutive poles of a circuit, cyclically for a ring; a horseshoe's one pair.
std::vector<std::pair<int, int>> neighbouring_poles(const ir::Circuit& circuit);

}  // namespace ambc::model
