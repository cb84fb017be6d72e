// `ambc report --json`: the derived model as one JSON object. Other tools read
// it, so keys are stable: name, dofs, coils, poles, V, K, X (see docs/report.md).
#pragma once

#include <nlohmann/json.hpp>

#include "model/magnetic_model.hpp"
#include "solve/dynamics/dynamics.hpp"
#include "solve/bias/fault_cases.hpp"
#include "solve/nominal.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

namespace ambc::emit {

// Keys keep their insertion order so the printed report is deterministic.
// What the later stages solved, each absent when the spec did not ask for it.
struct ReportInputs {
    const solve::LinearizationResult* linearization = nullptr;  // adds "linearization" (emit/report/bias_report.hpp)
    const solve::ElectricalStage* electrical = nullptr;          // adds the dynamic model's keys (emit/targets/dynamics_emitter.hpp)
    const solve::PowerOptimalSolution* power_optimal = nullptr;  // adds "power_optimal" (emit/report/power_optimal_json.hpp)
};

nlohmann::ordered_json json_report(const model::MagneticModel& model, const solve::NominalModel& nominal,
                                   const ReportInputs& inputs = {});

}  // namespace ambc::emit
