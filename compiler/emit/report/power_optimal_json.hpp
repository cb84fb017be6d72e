// The report's `power_optimal` key: power against force (power paper Figure 5)
// beside the bias linearization of eq 28, and saturation limits per direction.
#pragma once

#include <nlohmann/json.hpp>

#include "model/magnetic_model.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

namespace ambc::emit {

nlohmann::ordered_json power_optimal_json(const model::MagneticModel& model,
                                          const solve::PowerOptimalSolution& solution);

}  // namespace ambc::emit
