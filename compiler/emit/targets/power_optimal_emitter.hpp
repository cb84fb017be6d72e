// Writes `<name>/<name>_power_optimal.hpp`: the power-optimal inverse as a
// constexpr Hermite table and currents_optimal(force), on top of the base header.
#pragma once

#include "emit/targets/header_emitter.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

namespace ambc::emit {

GeneratedFile emit_power_optimal_header(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution);

}  // namespace ambc::emit
