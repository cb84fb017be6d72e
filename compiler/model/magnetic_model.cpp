#include "model/magnetic_model.hpp"

#include <string>

namespace ambc::model {

namespace {

using GiNaC::ex;

const ex& mu0() {
    static const ex value = 4 * GiNaC::Pi / GiNaC::numeric(10000000);
    return value;
}

}  // namespace

MagneticModel derive(const ir::Actuator& actuator) {
    MagneticModel model;
    model.actuator = actuator;
    const ir::Actuator& a = model.actuator;
    model.coils = coil_basis(a);

    const auto n = a.poles.size();
    const auto m = static_cast<std::size_t>(model.coils.K.cols());
    const auto p = a.dofs.size();
    model.pole_count = n;
    model.coil_count = m;
    model.dof_count = p;

    for (const auto& dof : a.dofs) {
        model.position.push_back(dof.symbol);
        model.nominal[dof.symbol] = dof.nominal;
    }
    for (std::size_t k = 0; k < m; ++k)
        model.currents.emplace_back("ambc_current_" + std::to_string(k + 1));

    model.gap_gradient.assign(p, std::vector<ex>(n));
    model.energy_diagonal_gradient.assign(p, std::vector<ex>(n));
    for (std::size_t j = 0; j < n; ++j) {
        const auto& pole = a.poles[j];
        model.gaps.push_back(pole.gap);
        model.energy_diagonal.push_back(pole.gap * pole.area / (2 * mu0()));
        for (std::size_t k = 0; k < p; ++k) {
            const ex dg = pole.gap.diff(GiNaC::ex_to<GiNaC::symbol>(model.position[k]));
            model.gap_gradient[k][j] = dg;
            model.energy_diagonal_gradient[k][j] = dg * pole.area / (2 * mu0());
        }
    }

    for (std::size_t j = 0; j < n; ++j) {
        ex current = 0;
        for (std::size_t k = 0; k < m; ++k)
            current += model.coils.K(static_cast<unsigned>(j), static_cast<unsigned>(k)) * model.currents[k];
        model.pole_currents.push_back(current);
    }

    // Closed-form V(q) and B(Î, q), circuit by circuit (see the header). Each
    // 1/g_j is built once and shared: GiNaC normalises every new power of a
    // sum, and that normalisation is most of the derivation's cost.
    std::vector<ex> inverse_gap, permeance;  // 1/g_j, P_j/mu0 = A_j/g_j
    for (const auto& pole : a.poles) {
        inverse_gap.push_back(GiNaC::pow(pole.gap, -1));
        permeance.push_back(pole.area * inverse_gap.back());
    }
    model.V = GiNaC::matrix(static_cast<unsigned>(n), static_cast<unsigned>(n));
    model.flux.assign(n, 0);
    for (const auto& circuit : a.circuits) {
        ex permeance_sum = 0;
        ex weighted_mmf = 0;
        for (int j : circuit.poles) {
            const auto uj = static_cast<std::size_t>(j);
            permeance_sum += permeance[uj];
            weighted_mmf += permeance[uj] * a.poles[uj].turns * model.pole_currents[uj];
        }
        const ex inverse_sum = GiNaC::pow(permeance_sum, -1);
        const ex node_potential = weighted_mmf * inverse_sum;
        std::vector<ex> share;  // P_k N_k / S: how much of pole k's mmf every pole of the circuit sees
        for (int k : circuit.poles)
            share.push_back(permeance[static_cast<std::size_t>(k)] * a.poles[static_cast<std::size_t>(k)].turns *
                            inverse_sum);
        for (int j : circuit.poles) {
            const auto& pole = a.poles[static_cast<std::size_t>(j)];
            const auto uj = static_cast<unsigned>(j);
            const ex scale = mu0() * inverse_gap[uj];
            model.flux[uj] = scale * (pole.turns * model.pole_currents[uj] - node_potential);
            for (std::size_t t = 0; t < circuit.poles.size(); ++t) {
                const int k = circuit.poles[t];
                model.V(uj, static_cast<unsigned>(k)) = j == k ? scale * (pole.turns - share[t]) : -scale * share[t];
            }
        }
    }

    std::vector<ex> flux_squared;
    for (const auto& b : model.flux) flux_squared.push_back(GiNaC::pow(b, 2));
    model.energy = 0;
    for (std::size_t j = 0; j < n; ++j) model.energy += model.energy_diagonal[j] * flux_squared[j];
    for (std::size_t k = 0; k < p; ++k) {
        ex f = 0;
        for (std::size_t j = 0; j < n; ++j) f -= model.energy_diagonal_gradient[k][j] * flux_squared[j];
        model.force.push_back(f);
    }
    return model;
}

std::vector<GiNaC::matrix> MagneticModel::force_matrices() const {
    const GiNaC::matrix vk = V.mul(coils.K);
    std::vector<GiNaC::matrix> result;
    for (std::size_t k = 0; k < dof_count; ++k) {
        GiNaC::matrix x(static_cast<unsigned>(coil_count), static_cast<unsigned>(coil_count));
        for (unsigned r = 0; r < coil_count; ++r) {
            for (unsigned c = r; c < coil_count; ++c) {
                ex entry = 0;
                for (unsigned j = 0; j < pole_count; ++j) {
                    const ex& d = energy_diagonal_gradient[k][j];
                    if (!d.is_zero()) entry -= vk(j, r) * d * vk(j, c);
                }
                x(r, c) = entry;
                x(c, r) = entry;
            }
        }
        result.push_back(x);
    }
    return result;
}

}  // namespace ambc::model
