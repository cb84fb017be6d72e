#include "emit/io/output_plan.hpp"

namespace ambc::emit {

std::vector<std::string> output_files(const ir::Actuator& actuator) {
    const std::string& name = actuator.name;
    const std::string folder = name + "/";
    std::vector<std::string> files{folder + name + ".hpp"};
    if (actuator.power_optimal) files.push_back(folder + name + "_power_optimal.hpp");
    files.push_back(folder + name + ".json");
    // Whether the linearization turns out feasible is known only after
    // solving; the header is written either way and says so (bias.hpp.mustache).
    if (actuator.linearization) files.push_back(folder + name + "_bias.hpp");
    if (actuator.electrical) {
        files.push_back(folder + name + "_dynamics.hpp");
        files.push_back(folder + name + "_dynamics.m");
    }
    return files;
}

std::vector<std::string> possible_output_names(const std::string& name) {
    return {name + ".hpp",           name + ".json",         name + "_bias.hpp",
            name + "_power_optimal.hpp", name + "_dynamics.hpp", name + "_dynamics.m"};
}

}  // namespace ambc::emit
