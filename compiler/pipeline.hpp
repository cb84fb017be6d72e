// The compiler's one direction of flow, stage by stage:
//   spec (YAML) -> IR -> symbolic model -> numbers at nominal -> emitted files.
// Each stage lives in its own folder (frontend/, ir/, model/, solve/, emit/) and can
// be called alone; this file only strings them together for the driver.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "emit/targets/header_emitter.hpp"
#include "model/electrical_model.hpp"
#include "model/magnetic_model.hpp"
#include "solve/dynamics/dynamics.hpp"
#include "solve/bias/fault_cases.hpp"
#include "solve/nominal.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"
#include "progress.hpp"

namespace ambc {

using solve::ElectricalStage;

struct Compilation {
    model::MagneticModel model;
    solve::NominalModel nominal;
    std::optional<ElectricalStage> electrical;
    // Solved when the spec has iron.saturation or asks for a linearization.
    std::optional<solve::LinearizationResult> linearization;
    std::optional<solve::PowerOptimalSolution> power_optimal;  // when the spec asks for `inverse: power_optimal`
    // What the solve found that does not stop the compile (an unstable closed
    // loop): the driver prints them, file:line:col: warning: ...
    std::vector<Diagnostic> warnings;
};

// The electrical stage of a derived model (nullopt without an amplifier).
std::optional<ElectricalStage> derive_electrical_stage(const model::MagneticModel& model);

// The numbers at the nominal position, after the checks of solve/degeneracy.hpp:
// throws SpecError naming the circuit, coil set, pole or dof that makes the
// model singular or undefined there.
solve::NominalModel derive_checked_nominal(const model::MagneticModel& model);

// Throws SpecError for anything wrong with the spec. `progress` (may be null)
// hears of every stage.
Compilation compile_spec_file(const std::string& path, Progress* progress = nullptr);
// The same for a spec already read (spec::read_spec_text).
Compilation compile_actuator(const ir::Actuator& actuator, Progress* progress = nullptr);

// `ambc check`: every check that needs no solving. Reads the spec, derives
// the model and checks it at the nominal position (solve/degeneracy.hpp);
// what only solving can find (a listed failure set that cannot be
// linearized, a power-optimal table short of its accuracy) is left to compile.
// Throws SpecError.
// `warnings` (may be null) receives what the checks found that does not stop
// the compile, as Compilation::warnings.
model::MagneticModel check_actuator(const ir::Actuator& actuator, Progress* progress = nullptr,
                                    std::vector<Diagnostic>* warnings = nullptr);

// The JSON report: the base model's keys, then each later stage's (docs/report.md).
nlohmann::ordered_json report_json(const Compilation& compilation);

// Every file `ambc compile` writes for one spec, in memory: exactly the
// files emit::output_files names for its spec (std::logic_error otherwise).
std::vector<emit::GeneratedFile> generate_files(const Compilation& compilation, Progress* progress = nullptr);

}  // namespace ambc
