// Writes <name>/<name>_bias.hpp: the bank of linearizations (bias paper eq 28)
// for the spec's coils and every failure case solved at compile time, switched
// by a fault mask in O(1).
#pragma once

#include "emit/targets/header_emitter.hpp"
#include "model/magnetic_model.hpp"
#include "solve/bias/fault_cases.hpp"
#include "solve/nominal.hpp"

namespace ambc::emit {

GeneratedFile emit_bias_header(const model::MagneticModel& model, const solve::NominalModel& nominal,
                               const solve::LinearizationResult& result);

}  // namespace ambc::emit
