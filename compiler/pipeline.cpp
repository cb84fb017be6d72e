#include "pipeline.hpp"

#include "emit/json_report.hpp"
#include "emit/power_optimal_emitter.hpp"
#include "spec/spec_reader.hpp"

namespace ambc {

Compilation compile_spec_file(const std::string& path) {
    Compilation c;
    c.model = model::derive(spec::read_spec_file(path));
    c.nominal = solve::evaluate_nominal(c.model);
    if (c.model.actuator.power_optimal) c.power_optimal = solve::solve_power_optimal(c.model, c.nominal);
    return c;
}

std::vector<emit::GeneratedFile> generate_files(const Compilation& compilation) {
    std::vector<emit::GeneratedFile> files;
    files.push_back(emit::emit_header(compilation.model, compilation.nominal));
    if (compilation.power_optimal)
        files.push_back(emit::emit_power_optimal_header(compilation.model, *compilation.power_optimal));
    const auto& name = compilation.model.actuator.name;
    files.push_back({name + "/" + name + ".json", emit::json_report(compilation.model, compilation.nominal).dump(2) + "\n"});
    return files;
}

}  // namespace ambc
