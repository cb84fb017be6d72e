#include "model/electrical_model.hpp"

#include "model/pole_path.hpp"

#include <algorithm>
#include <stdexcept>

namespace ambc::model {

namespace {

using GiNaC::ex;

}  // namespace

ElectricalModel derive_electrical(const MagneticModel& model) {
    const ir::Actuator& a = model.actuator;
    if (!a.electrical || !a.coils.resistance) throw std::logic_error("derive_electrical without an amplifier");
    const ir::Electrical& el = *a.electrical;
    ElectricalModel e;
    const auto n = static_cast<unsigned>(model.pole_count);
    const auto p = model.dof_count;

    e.circuit_sets = alive_sets(a);
    const auto ms = static_cast<unsigned>(e.circuit_sets.size());
    for (unsigned c = 0; c < ms; ++c) e.circuit_currents.emplace_back("ambc_circuit_current_" + std::to_string(c + 1));

    e.C = exact_set_to_pole(a, e.circuit_sets);
    for (unsigned c = 0; c < ms; ++c) {
        const auto& set = a.coils.sets[static_cast<std::size_t>(e.circuit_sets[c])];
        e.circuit_resistance.push_back(*a.coils.resistance * static_cast<int>(set.members.size()));
    }

    std::vector<ex> pole_current(n, 0);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned c = 0; c < ms; ++c) pole_current[j] += e.C(j, c) * e.circuit_currents[c];
    std::vector<ex> flux(n, 0);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned k = 0; k < n; ++k)
            if (!model.V(j, k).is_zero()) flux[j] += model.V(j, k) * pole_current[k];

    // Flux through each pole's coil: its gap's, plus the slot leakage it
    // sends to its neighbours, P_L (N_j I_j - N_n I_n) to each (ir::Leakage).
    std::vector<ex> coil_flux(n);
    for (unsigned j = 0; j < n; ++j) coil_flux[j] = a.poles[j].area * flux[j];
    if (a.leakage && !a.leakage->permeance.is_zero())
        for (const auto& circuit : a.circuits)
            for (const auto& [i, k] : neighbouring_poles(circuit)) {
                const auto ui = static_cast<unsigned>(i), uk = static_cast<unsigned>(k);
                const ex leak = a.leakage->permeance *
                                (a.poles[ui].turns * pole_current[ui] - a.poles[uk].turns * pole_current[uk]);
                coil_flux[ui] += leak;
                coil_flux[uk] -= leak;
            }
    e.linkage.assign(ms, 0);
    for (unsigned c = 0; c < ms; ++c)
        for (unsigned j = 0; j < n; ++j)
            if (!e.C(j, c).is_zero()) e.linkage[c] += e.C(j, c) * a.poles[j].turns * coil_flux[j];
    // The same force law as the magnetic model (eq 13), in circuit currents.
    for (std::size_t k = 0; k < p; ++k) {
        ex f = 0;
        for (unsigned j = 0; j < n; ++j)
            if (!model.energy_diagonal_gradient[k][j].is_zero())
                f -= model.energy_diagonal_gradient[k][j] * GiNaC::pow(flux[j], 2);
        e.force.push_back(f);
    }

    e.operating_point = model.nominal;
    for (unsigned c = 0; c < ms; ++c)
        e.operating_point[e.circuit_currents[c]] =
            el.operating_point.currents[static_cast<std::size_t>(e.circuit_sets[c])];
    e.inductance_exact = inductance_at_nominal(model, e);
    return e;
}

GiNaC::matrix inductance_at_nominal(const MagneticModel& model, const ElectricalModel& e) {
    const auto ms = static_cast<unsigned>(e.circuit_currents.size());
    GiNaC::matrix L(ms, ms);
    // λ is linear in I_s: its coefficients are the inductances, exact in q.
    for (unsigned r = 0; r < ms; ++r)
        for (unsigned c = 0; c < ms; ++c)
            L(r, c) = GiNaC::normal(e.linkage[r].diff(e.circuit_currents[c]).subs(model.nominal));
    return L;
}

}  // namespace ambc::model
