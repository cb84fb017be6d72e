// The "linearization" key of `ambc report --json` (bias paper §3-5): one entry
// per failure case with W, K, the bias, the load capacity and what limits it.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "model/magnetic_model.hpp"
#include "solve/bias/fault_cases.hpp"

namespace ambc::emit {

nlohmann::ordered_json linearization_report(const model::MagneticModel& model,
                                            const solve::LinearizationResult& result);

// The same for a person (`ambc report SPEC`): per case c0, the load capacity,
// the element that limits it, and its certificate.
std::string linearization_text(const model::MagneticModel& model, const solve::LinearizationResult& result);

}  // namespace ambc::emit
