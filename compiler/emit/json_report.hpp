// `ambc report --json`: the derived model as one JSON object. Other tools read
// it, so keys are stable: name, dofs, coils, poles, V, K, X (see docs/report.md).
#pragma once

#include <nlohmann/json.hpp>

#include "model/magnetic_model.hpp"
#include "solve/dynamics.hpp"
#include "solve/fault_cases.hpp"
#include "solve/nominal.hpp"

namespace ambc::emit {

// Keys keep their insertion order so the printed report is deterministic.
// With a solved linearization, adds its "linearization" key (emit/bias_report.hpp);
// with an electrical stage, the dynamic model's keys follow (emit/dynamics_emitter.hpp).
nlohmann::ordered_json json_report(const model::MagneticModel& model, const solve::NominalModel& nominal,
                                   const solve::LinearizationResult* linearization = nullptr,
                                   const solve::ElectricalStage* electrical = nullptr);

}  // namespace ambc::emit
