// What a failure case's verified W gives (bias paper §4-5): its bias c0
// (eq 28 at the best ζ, or the spec's), load capacity with the limiting
// element and direction (eq 44-47), the capacity along each axis and round a
// polar curve, eq 27's residual, and the certificate (KKT residual, gap to
// the pole-flux bound). solve/bias/fault_cases decides which W; this file
// reports what it is worth.
#pragma once

#include <Eigen/Dense>

#include <optional>

#include "model/magnetic_model.hpp"
#include "solve/bias/fault_cases.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

class LinearizationSystem;

struct CaseEvaluationSetting {
    const model::MagneticModel& model;
    const NominalModel& nominal;
    const LinearizationResult& result;  // flux maps, capacity dofs, saturation, pole-flux bound
    std::optional<double> fixed_bias;   // the spec's c0, if it fixes one
};

// Fills c's bias, capacities, limiting element, polar curve, residual and
// certificate for its W (balanced to the best ζ first). Vs: flux map S · V · K.
void evaluate_case(CaseSolution& c, const CaseEvaluationSetting& setting, const Eigen::MatrixXd& Vs,
                   const LinearizationSystem& system);

}  // namespace ambc::solve
