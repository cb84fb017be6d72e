// `ambc report SPEC`: the derived model for a person at a terminal.
#pragma once

#include <string>
#include <vector>

#include "ir/diagnostics.hpp"
#include "model/magnetic_model.hpp"
#include "solve/nominal.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

namespace ambc::emit {

std::string text_report(const model::MagneticModel& model, const solve::NominalModel& nominal);

// The power-optimal inverse (spec `inverse:`): bias, table and its accuracy,
// the independent check, where the flux reaches B_sat, the flux-limited table.
std::string power_optimal_text(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution);

// What a designer must hear at compile (file:line:col at the spec's
// `inverse:`): a table whose force range drives a flux to B_sat, past which
// its currents follow a linear-iron model the actuator no longer obeys.
std::vector<Diagnostic> power_optimal_warnings(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution);

}  // namespace ambc::emit
