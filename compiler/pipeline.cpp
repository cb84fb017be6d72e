#include "pipeline.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "emit/targets/dynamics_emitter.hpp"
#include "emit/targets/bias_emitter.hpp"
#include "emit/report/json_report.hpp"
#include "emit/io/output_plan.hpp"
#include "emit/targets/power_optimal_emitter.hpp"
#include "solve/degeneracy.hpp"
#include "solve/dynamics/dynamics_check.hpp"
#include "frontend/spec_reader.hpp"

namespace ambc {

solve::NominalModel derive_checked_nominal(const model::MagneticModel& model) {
    solve::check_coils_make_flux(model);
    solve::check_gaps_at_nominal(model);
    solve::NominalModel nominal = solve::evaluate_nominal(model);
    solve::check_forces(model, nominal);
    return nominal;
}

namespace {

// "coils 3, 4 failed (poles 5, 6, 4)": coils as the spec's coil sets number
// them, with the poles they wind, so that a series coil is never mistaken for
// a pole of the same number.
std::string failed_coils_text(const ir::Actuator& a, const std::vector<int>& failed_sets) {
    std::string coils, poles;
    for (int s : failed_sets) {
        coils += (coils.empty() ? "" : ", ") + std::to_string(s + 1);
        for (const auto& member : a.coils.sets[static_cast<std::size_t>(s)].members)
            poles += (poles.empty() ? "" : ", ") + std::to_string(a.poles[static_cast<std::size_t>(member.pole)].number);
    }
    const bool one_coil = failed_sets.size() == 1, one_pole = poles.find(',') == std::string::npos;
    return std::string(one_coil ? "coil " : "coils ") + coils + " failed (" + (one_pole ? "pole " : "poles ") + poles + ")";
}

std::string linearization_stage(const ir::Actuator& a) {
    const auto& lin = *a.linearization;
    if (lin.all_faults) return fmt::format("solving the bias linearization for every failure of the {} coils", a.coils.sets.size());
    if (lin.faults.empty()) return "solving the bias linearization";
    return fmt::format("solving the bias linearization and {} failure case{}", lin.faults.size(), lin.faults.size() == 1 ? "" : "s");
}

}  // namespace

Compilation compile_spec_file(const std::string& path, Progress* progress) {
    ir::Actuator actuator;
    {
        ProgressStage stage(progress, path, "reading the spec");
        actuator = spec::read_spec_file(path);
    }
    return compile_actuator(actuator, progress);
}

model::MagneticModel check_actuator(const ir::Actuator& actuator, Progress* progress, std::vector<Diagnostic>* warnings) {
    model::MagneticModel model;
    {
        ProgressStage stage(progress, actuator.name, "deriving the model");
        model = model::derive(actuator);
    }
    {
        ProgressStage stage(progress, actuator.name, "checking the model at the nominal position");
        derive_checked_nominal(model);
    }
    // The dynamics and the closed loop are linear algebra at the operating
    // point (tens of milliseconds), and what makes them impossible (a current
    // mode nothing determines, a K_i without the rank a default distribution
    // needs) is a fault of the spec: `check` must refuse it as `compile` does.
    if (model.actuator.electrical) {
        ProgressStage stage(progress, actuator.name, "deriving the amplifier and actuator dynamics");
        const auto electrical = derive_electrical_stage(model);
        if (warnings && electrical && electrical->closed_loop)
            warnings->insert(warnings->end(), electrical->closed_loop->warnings.begin(), electrical->closed_loop->warnings.end());
    }
    return model;
}

Compilation compile_actuator(const ir::Actuator& actuator, Progress* progress) {
    const std::string& name = actuator.name;
    Compilation c;
    {
        ProgressStage stage(progress, name, "deriving the model");
        c.model = model::derive(actuator);
    }
    {
        ProgressStage stage(progress, name, "checking the model at the nominal position");
        c.nominal = derive_checked_nominal(c.model);
    }
    if (const auto& lin = c.model.actuator.linearization) {
        {
            ProgressStage stage(progress, name, linearization_stage(c.model.actuator));
            c.linearization = solve::solve_linearization(c.model, c.nominal, progress);
        }
        // A failure set the user listed must be linearizable: an approximation
        // in its place would be silent; under `faults: all` an infeasible case
        // is a report entry instead.
        std::vector<Diagnostic> problems;
        for (const auto& cs : c.linearization->cases) {
            if (cs.listed < 0 || cs.feasible) continue;
            problems.push_back({lin->faults_where[static_cast<std::size_t>(cs.listed)],
                                "cannot linearize with " + failed_coils_text(c.model.actuator, cs.failed_sets) + ": " +
                                    cs.reason});
        }
        if (!problems.empty()) throw SpecError(std::move(problems));
    }
    if (c.model.actuator.electrical) {
        ProgressStage stage(progress, name, "deriving the amplifier and actuator dynamics");
        c.electrical = derive_electrical_stage(c.model);
        if (c.electrical->closed_loop)
            c.warnings.insert(c.warnings.end(), c.electrical->closed_loop->warnings.begin(), c.electrical->closed_loop->warnings.end());
    }
    if (c.model.actuator.power_optimal) {
        ProgressStage stage(progress, name, "building the power-optimal inverse table");
        c.power_optimal = solve::solve_power_optimal(c.model, c.nominal, c.linearization ? &*c.linearization : nullptr);
    }
    return c;
}

std::optional<ElectricalStage> derive_electrical_stage(const model::MagneticModel& model) {
    if (!model.actuator.electrical) return std::nullopt;
    ElectricalStage stage;
    stage.model = model::derive_electrical(model);
    stage.numbers = solve::evaluate_electrical(model, stage.model);
    stage.dynamics = solve::build_dynamics(model, stage.numbers);
    solve::verify_dynamics(model, stage);
    if (model.actuator.electrical->controller)
        stage.closed_loop = solve::analyse_closed_loop(model, stage.numbers, stage.dynamics);
    return stage;
}

nlohmann::ordered_json report_json(const Compilation& compilation) {
    emit::ReportInputs inputs;
    if (compilation.linearization) inputs.linearization = &*compilation.linearization;
    if (compilation.electrical) inputs.electrical = &*compilation.electrical;
    if (compilation.power_optimal) inputs.power_optimal = &*compilation.power_optimal;
    return emit::json_report(compilation.model, compilation.nominal, inputs);
}

std::vector<emit::GeneratedFile> generate_files(const Compilation& compilation, Progress* progress) {
    const auto& name = compilation.model.actuator.name;
    ProgressStage stage(progress, name, "writing the generated code");
    std::vector<emit::GeneratedFile> files;
    files.push_back(emit::emit_header(compilation.model, compilation.nominal));
    if (compilation.power_optimal)
        files.push_back(emit::emit_power_optimal_header(compilation.model, *compilation.power_optimal));
    files.push_back({name + "/" + name + ".json", report_json(compilation).dump(2) + "\n"});
    // Written whether or not the base case could be linearized: the set of
    // outputs depends on the spec alone, and the header says which it is.
    if (compilation.linearization)
        files.push_back(emit::emit_bias_header(compilation.model, compilation.nominal, *compilation.linearization));
    if (compilation.electrical)
        for (auto& file : emit::emit_dynamics(compilation.model, *compilation.electrical)) files.push_back(std::move(file));

    const std::vector<std::string> planned = emit::output_files(compilation.model.actuator);
    std::vector<std::string> made;
    for (const auto& f : files) made.push_back(f.relative_path);
    if (made != planned) throw std::logic_error("the generated files of " + name + " differ from emit::output_files");
    return files;
}

}  // namespace ambc
