// Specs that read well but describe an actuator whose model is singular or
// undefined at the nominal position: each check names the pole, coil set,
// circuit or dof responsible and points at where the spec defines it.
//
// The reader already rejects what one key shows on its own (a non-positive
// gap, area or turns, a gap without a dof, a circuit of one pole). What is
// left needs the derived model: which currents make flux at all (eq 4-9),
// whether the gaps have finite derivatives where the force and stiffness are
// taken (eq 13), and whether every dof gets a force matrix X_j of its own
// (eq 16). The pipeline runs these before anything is solved or written.
#pragma once

#include "model/magnetic_model.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

// Exact, from the structure of the spec: a circuit all of whose coils failed,
// and a coil set whose current makes no flux anywhere (it gives every pole of
// each circuit it touches the same ampere-turns, so the loop law's right-hand
// side, N I of eq 4, is zero). Throws SpecError.
void check_coils_make_flux(const model::MagneticModel& model);

// Every pole's gap, its first derivatives (force, eq 13) and its second
// derivatives (stiffness) have finite values at the nominal position, and the
// gap, area and turns are within double range. Throws SpecError at the gap.
void check_gaps_at_nominal(const model::MagneticModel& model);

// Every dof gets a force from some current (X_j ≠ 0, eq 16), and no dof's
// force matrix is a fixed combination of the others' (the actuator could not
// push it independently, and no linearization of eq 24 exists). Throws
// SpecError at the dof.
void check_forces(const model::MagneticModel& model, const NominalModel& nominal);

}  // namespace ambc::solve
