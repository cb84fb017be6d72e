// The dynamic model's emitted forms: `<name>/<name>_dynamics.hpp` (constexpr
// L, R, E, Ki, Kx and the state-space matrices, continuous and discrete),
// `<name>/<name>_dynamics.m` (the same for Octave/MATLAB), and the report's
// JSON keys (Ki, Kx, L, poles, bode, ...).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "emit/targets/header_emitter.hpp"
#include "solve/dynamics/dynamics.hpp"

namespace ambc::emit {

std::vector<GeneratedFile> emit_dynamics(const model::MagneticModel& model, const solve::ElectricalStage& stage);

// The dynamic model's part of `ambc report` (text).
std::string dynamics_text(const model::MagneticModel& model, const solve::ElectricalStage& stage);

// Adds the dynamic model's keys to a report.
void add_dynamics_json(nlohmann::ordered_json& report, const model::MagneticModel& model,
                       const solve::ElectricalStage& stage);

}  // namespace ambc::emit
