#include "pipeline.hpp"

#include "emit/dynamics_emitter.hpp"
#include "emit/json_report.hpp"
#include "spec/spec_reader.hpp"

namespace ambc {

Compilation compile_spec_file(const std::string& path) {
    Compilation c;
    c.model = model::derive(spec::read_spec_file(path));
    c.nominal = solve::evaluate_nominal(c.model);
    c.electrical = derive_electrical_stage(c.model);
    return c;
}

std::optional<ElectricalStage> derive_electrical_stage(const model::MagneticModel& model) {
    if (!model.actuator.electrical) return std::nullopt;
    ElectricalStage stage;
    stage.model = model::derive_electrical(model);
    stage.numbers = solve::evaluate_electrical(model, stage.model);
    stage.dynamics = solve::build_dynamics(model, stage.numbers);
    return stage;
}

nlohmann::ordered_json report_json(const Compilation& compilation) {
    const solve::ElectricalStage* electrical = compilation.electrical ? &*compilation.electrical : nullptr;
    return emit::json_report(compilation.model, compilation.nominal, electrical);
}

std::vector<emit::GeneratedFile> generate_files(const Compilation& compilation) {
    std::vector<emit::GeneratedFile> files;
    files.push_back(emit::emit_header(compilation.model, compilation.nominal));
    const auto& name = compilation.model.actuator.name;
    const solve::ElectricalStage* electrical = compilation.electrical ? &*compilation.electrical : nullptr;
    files.push_back({name + "/" + name + ".json", report_json(compilation).dump(2) + "\n"});
    if (electrical)
        for (auto& file : emit::emit_dynamics(compilation.model, *electrical)) files.push_back(std::move(file));
    return files;
}

}  // namespace ambc
