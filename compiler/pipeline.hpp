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
#include "solve/nominal.hpp"
#include "solve/power_optimal_inverse.hpp"

namespace ambc {

struct Compilation {
    model::MagneticModel model;
    solve::NominalModel nominal;
    std::optional<solve::PowerOptimalSolution> power_optimal;  // when the spec asks for `inverse: power_optimal`
};

// Throws SpecError for anything wrong with the spec.
Compilation compile_spec_file(const std::string& path);

// Every file `ambc compile` writes for one spec, in memory.
std::vector<emit::GeneratedFile> generate_files(const Compilation& compilation);

}  // namespace ambc
