// The flux path of one pole in series: its gap, widened by fringing, and the
// iron it crosses when that iron is not ideal (issue 16).
//
// All in units of 1/mu0 (so that the ideal circuit's permeance is A/g):
//   P_gap,j(g)    = A_j/g + k (2 e_j/pi) ln(1 + pi r_j/(2 g))  fringing (k = 0: A_j/g)
//   rho_gap,j(g)  = 1/P_gap,j(g)
//   rho_iron,j    = l_fe,j / (mu_r A_fe,j)                     iron.permeability
//   P_j(g)        = 1 / (rho_gap,j + rho_iron,j)               the pole's permeance / mu0
// The fringing term is the edge permeance of Roters (Electromagnetic Devices,
// 1941) in the form Hanselman (Brushless Permanent Magnet Motor Design, 2nd
// ed., §2.4) derives: flux leaving a pole's flank at height x above its face
// runs a quarter circle of radius x and then the gap g, so an edge of length
// e_edge carries (2 e_edge/pi) ln(1 + pi r/(2g)) over the reach r of the
// flank. e_j is the edge length of face j: 2 l_j + 2 w_j (the two edges along
// the stack and the two across its ends), 2 l_j for a 2-D cross-section. It
// grows as the gap closes, so it adds force: dP/dg = -A/g^2 - k (2 e/pi)
// a/(g (g + a)), a = pi r/2, about 4 g/(pi w) more force than the face alone
// for a 2-D pole of width w at k = 1. (The first form tried, the face widened
// by k g at each edge, A(1 + kg/w)(1 + kg/l)/g, changes P only by terms
// constant or linear in g: it can lower the force, never raise it, while a
// finite-element model of a real stator shows more force than A/g gives.)
// k = 1 is the textbook permeance; `ambc fem` fits k to a finite-element model.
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
// P_gap,j: the face's A_j/g and, with fringing, its edges' permeance.
GiNaC::ex gap_permeance(const ir::Actuator& actuator, std::size_t pole, const GiNaC::ex& gap);
GiNaC::ex pole_permeance(const ir::Actuator& actuator, std::size_t pole, const GiNaC::ex& gap);

// The pairs of neighbouring poles a slot's leakage joins (ir::Leakage): each
// two consecutive poles of a circuit, cyclically for a ring; a horseshoe's one pair.
std::vector<std::pair<int, int>> neighbouring_poles(const ir::Circuit& circuit);

}  // namespace ambc::model
