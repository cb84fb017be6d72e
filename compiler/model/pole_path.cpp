#include "model/pole_path.hpp"

namespace ambc::model {

bool ideal_pole_paths(const ir::Actuator& actuator) {
    return !actuator.iron.permeability && !actuator.fringing;
}

GiNaC::ex gap_permeance(const ir::Actuator& actuator, std::size_t pole, const GiNaC::ex& gap) {
    const GiNaC::ex& area = actuator.poles[pole].area;
    if (!actuator.fringing || actuator.fringing->factor.is_zero()) return area / gap;
    const auto& f = *actuator.fringing;
    const GiNaC::ex edges = 2 * f.lengths[pole] + (f.stack_ends ? 2 * f.widths[pole] : GiNaC::ex(0));
    return area / gap + f.factor * 2 * edges / GiNaC::Pi * GiNaC::log(1 + GiNaC::Pi * f.reaches[pole] / (2 * gap));
}

GiNaC::ex gap_reluctance(const ir::Actuator& actuator, std::size_t pole, const GiNaC::ex& gap) {
    if (!actuator.fringing || actuator.fringing->factor.is_zero()) return gap / actuator.poles[pole].area;
    return GiNaC::pow(gap_permeance(actuator, pole, gap), -1);
}

GiNaC::ex iron_reluctance(const ir::Actuator& actuator, std::size_t pole) {
    if (!actuator.iron.permeability) return 0;
    return actuator.iron.path_lengths[pole] / (*actuator.iron.permeability * actuator.iron.path_areas[pole]);
}

GiNaC::ex pole_permeance(const ir::Actuator& actuator, std::size_t pole, const GiNaC::ex& gap) {
    return GiNaC::pow(gap_reluctance(actuator, pole, gap) + iron_reluctance(actuator, pole), -1);
}

std::vector<std::pair<int, int>> neighbouring_poles(const ir::Circuit& circuit) {
    std::vector<std::pair<int, int>> pairs;
    const auto& poles = circuit.poles;
    if (poles.size() < 2) return pairs;
    for (std::size_t t = 0; t + 1 < poles.size(); ++t) pairs.emplace_back(poles[t], poles[t + 1]);
    if (poles.size() > 2) pairs.emplace_back(poles.back(), poles.front());
    return pairs;
}

}  // namespace ambc::model
