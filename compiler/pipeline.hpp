// The compiler's one direction of flow, stage by stage:
//   spec (YAML) -> IR -> symbolic model -> numbers at nominal -> emitted files.
// Each stage lives in its own folder (spec/, ir/, model/, solve/, emit/) and can
// be called alone; this file only strings them together for the driver.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "emit/header_emitter.hpp"
#include "model/magnetic_model.hpp"
#include "solve/fault_cases.hpp"
#include "solve/nominal.hpp"

namespace ambc {

struct Compilation {
    model::MagneticModel model;
    solve::NominalModel nominal;
    // Solved when the spec has iron.saturation or asks for a linearization.
    std::optional<solve::LinearizationResult> linearization;
};

// Throws SpecError for anything wrong with the spec.
Compilation compile_spec_file(const std::string& path);

// Every file `ambc compile` writes for one spec, in memory.
std::vector<emit::GeneratedFile> generate_files(const Compilation& compilation);

}  // namespace ambc
