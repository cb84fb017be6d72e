#include "model/magnetic_model.hpp"

#include "ir/physical_constants.hpp"
#include "model/evaluated_product.hpp"
#include "model/pole_path.hpp"

#include <algorithm>
#include <string>

namespace ambc::model {

namespace {

using GiNaC::ex;

// Cost model behind the way derive() builds its expressions: every new
// product GiNaC evaluates re-evaluates each of its powered factors (g_j^-1,
// the circuit's (Σ A_k/g_k)^-1, sqrt(2), (N I - u)^2), and each such power
// evaluation scans its base for an integer content (gcd/lcm of every
// coefficient) or tests a number for a perfect square. So the derivation
// builds each distinct product once and sums terms in one add, instead of
// chains of binary products, negations and +=. The trees are the ones the
// straightforward formulas give (GiNaC's evaluated form is canonical), so the
// emitted code does not change.

using ir::mu0;

const ex& inverse_two_mu0() {
    static const ex value = GiNaC::pow(2 * mu0(), -1);
    return value;
}

// A sum stores each term as (product without its number, number). Adding an
// evaluated c*x to a sum makes GiNaC copy x out of it and evaluate the copy
// again, every power in it included; sums built from these pairs skip that.
struct SumTerm {
    ex product;  // numeric coefficient 1 (or a symbol, or any non-product)
    GiNaC::numeric coefficient;
};

GiNaC::numeric coefficient_of(const ex& e) {
    if (!GiNaC::is_exactly_a<GiNaC::mul>(e)) return 1;
    const ex last = e.op(e.nops() - 1);
    return GiNaC::is_exactly_a<GiNaC::numeric>(last) ? GiNaC::ex_to<GiNaC::numeric>(last) : GiNaC::numeric(1);
}

// e = coefficient * product; one evaluation to strip the number. A sum is
// kept whole (GiNaC flattens it into the enclosing sum).
SumTerm as_term(const ex& e) {
    if (GiNaC::is_exactly_a<GiNaC::numeric>(e)) return {1, GiNaC::ex_to<GiNaC::numeric>(e)};
    const GiNaC::numeric c = coefficient_of(e);
    return {c.is_equal(1) ? e : e * c.inverse(), c};
}

ex sum(const std::vector<SumTerm>& terms) {
    const bool nested_sum = std::any_of(terms.begin(), terms.end(),
                                        [](const SumTerm& t) { return GiNaC::is_exactly_a<GiNaC::add>(t.product); });
    if (nested_sum) {  // let GiNaC flatten it
        GiNaC::exvector all;
        for (const auto& t : terms) all.push_back(t.product * t.coefficient);
        return GiNaC::dynallocate<GiNaC::add>(all);
    }
    GiNaC::epvector pairs;
    GiNaC::numeric constant = 0;
    for (const auto& t : terms) {
        if (t.coefficient.is_zero()) continue;
        if (GiNaC::is_exactly_a<GiNaC::numeric>(t.product))
            constant += t.coefficient * GiNaC::ex_to<GiNaC::numeric>(t.product);
        else
            pairs.emplace_back(t.product, t.coefficient);
    }
    return GiNaC::dynallocate<GiNaC::add>(std::move(pairs), constant);
}

}  // namespace

ex derivative(const ex& e, const GiNaC::symbol& q) {
    // Each operand is taken out once: op(i) of a sum or product builds and
    // evaluates that term or power anew (a sqrt(2) factor: a perfect-square test).
    const bool sum = GiNaC::is_exactly_a<GiNaC::add>(e);
    if (!sum && !GiNaC::is_exactly_a<GiNaC::mul>(e)) return e.has(q) ? e.diff(q) : ex(0);
    GiNaC::exvector operands(e.begin(), e.end());
    GiNaC::exvector terms;
    for (std::size_t i = 0; i < operands.size(); ++i) {
        if (!operands[i].has(q)) continue;
        if (sum) {
            terms.push_back(derivative(operands[i], q));
        } else {  // product rule, over the factors that depend on q only
            GiNaC::exvector factors = operands;
            factors[i] = derivative(operands[i], q);
            terms.push_back(GiNaC::dynallocate<GiNaC::mul>(factors));
        }
    }
    return GiNaC::dynallocate<GiNaC::add>(terms);
}

MagneticModel derive(const ir::Actuator& actuator) {
    MagneticModel model;
    model.actuator = actuator;
    const ir::Actuator& a = model.actuator;
    model.coils = coil_basis(a);

    const auto n = a.poles.size();
    const auto m = static_cast<std::size_t>(model.coils.K.cols());
    const auto p = a.dofs.size();
    model.pole_count = n;
    model.current_count = m;
    model.dof_count = p;

    for (const auto& dof : a.dofs) {
        model.position.push_back(dof.symbol);
        model.nominal[dof.symbol] = dof.nominal;
    }
    for (std::size_t k = 0; k < m; ++k)
        model.currents.emplace_back("ambc_current_" + std::to_string(k + 1));

    // D_jj = A_j^2 rho_j/(2 mu0), the energy of pole j's path per B_j^2 (its
    // flux B_j A_j through mu0 rho_j, model/pole_path.hpp); only the gap
    // depends on q, so (D_k)_jj = A_j^2 d(rho_gap,j)/dq_k/(2 mu0). Ideal: g_j A_j/(2 mu0).
    const bool ideal = ideal_pole_paths(a);
    model.gap_gradient.assign(p, std::vector<ex>(n));
    model.energy_diagonal_gradient.assign(p, std::vector<ex>(n));
    for (std::size_t j = 0; j < n; ++j) {
        const auto& pole = a.poles[j];
        const ex area_over_two_mu0 = pole.area * inverse_two_mu0();  // A_j/(2 mu0)
        const ex area_squared_over_two_mu0 = pole.area * area_over_two_mu0;
        const ex gap_part = ideal ? ex(0) : gap_reluctance(a, j, pole.gap);
        model.gaps.push_back(pole.gap);
        model.energy_diagonal.push_back(ideal ? pole.gap * area_over_two_mu0
                                              : area_squared_over_two_mu0 * (gap_part + iron_reluctance(a, j)));
        for (std::size_t k = 0; k < p; ++k) {
            const auto& qk = GiNaC::ex_to<GiNaC::symbol>(model.position[k]);
            const ex dg = derivative(pole.gap, qk);
            model.gap_gradient[k][j] = dg;
            model.energy_diagonal_gradient[k][j] =
                ideal ? dg * area_over_two_mu0 : area_squared_over_two_mu0 * derivative(gap_part, qk);
        }
    }

    // I = K Î. A column of K holds few distinct values (a ring's has two), so
    // each product K_jk Î_k is built (and split into its sum pair) once per value.
    std::vector<std::vector<std::pair<ex, SumTerm>>> current_terms(m);  // [k]: (K_jk, K_jk Î_k)
    const auto current_term = [&](std::size_t k, const ex& coefficient) -> const SumTerm& {
        for (const auto& [value, term] : current_terms[k])
            if (value.is_equal(coefficient)) return term;
        current_terms[k].emplace_back(coefficient, as_term(coefficient * model.currents[k]));
        return current_terms[k].back().second;
    };
    std::vector<std::vector<SumTerm>> pole_current_terms(n);  // kept for the fluxes' sums
    for (std::size_t j = 0; j < n; ++j) {
        std::vector<SumTerm>& terms = pole_current_terms[j];
        for (std::size_t k = 0; k < m; ++k) {
            const ex& coefficient = model.coils.K(static_cast<unsigned>(j), static_cast<unsigned>(k));
            if (!coefficient.is_zero()) terms.push_back(current_term(k, coefficient));
        }
        model.pole_currents.push_back(sum(terms));
    }

    // Closed-form V(q) and B(Î, q), circuit by circuit (see the header). Each
    // P_j, mu0 P_j/A_j, P_k N_k/S and -u is built once and shared.
    std::vector<ex> flux_scale, permeance;  // mu0 P_j/A_j (B_j per unit mmf drop), P_j/mu0 (ideal: mu0/g_j, A_j/g_j)
    for (std::size_t j = 0; j < n; ++j) {
        const auto& pole = a.poles[j];
        if (ideal) {
            const ex inverse_gap = GiNaC::pow(pole.gap, -1);
            permeance.push_back(pole.area * inverse_gap);
            flux_scale.push_back(mu0() * inverse_gap);
        } else {
            permeance.push_back(pole_permeance(a, j, pole.gap));
            flux_scale.push_back(mu0() * permeance.back() / pole.area);
        }
    }
    model.V = GiNaC::matrix(static_cast<unsigned>(n), static_cast<unsigned>(n));
    model.flux.assign(n, 0);
    for (const auto& circuit : a.circuits) {
        GiNaC::exvector permeances, weighted_mmfs;
        for (int j : circuit.poles) {
            const auto uj = static_cast<std::size_t>(j);
            permeances.push_back(permeance[uj]);
            weighted_mmfs.push_back(permeance[uj] * a.poles[uj].turns * model.pole_currents[uj]);
        }
        const ex inverse_sum = GiNaC::pow(GiNaC::dynallocate<GiNaC::add>(permeances), -1);
        // -u enters every pole's flux sum: split once, not re-evaluated n times.
        const SumTerm minus_node_potential = as_term(-(GiNaC::dynallocate<GiNaC::add>(weighted_mmfs) * inverse_sum));
        std::vector<ex> minus_share;  // -P_k N_k / S: how much of pole k's mmf every pole of the circuit sees
        for (int k : circuit.poles)
            minus_share.push_back(-(permeance[static_cast<std::size_t>(k)] * a.poles[static_cast<std::size_t>(k)].turns *
                                    inverse_sum));
        for (int j : circuit.poles) {
            const auto& pole = a.poles[static_cast<std::size_t>(j)];
            const auto uj = static_cast<unsigned>(j);
            const ex& scale = flux_scale[uj];
            std::vector<SumTerm> mmf;  // N_j I_j - u: numeric turns scale the current's pairs
            if (GiNaC::is_exactly_a<GiNaC::numeric>(pole.turns)) {
                for (const auto& t : pole_current_terms[uj])
                    mmf.push_back({t.product, GiNaC::ex_to<GiNaC::numeric>(pole.turns) * t.coefficient});
            } else {
                mmf.push_back(as_term(pole.turns * model.pole_currents[uj]));
            }
            mmf.push_back(minus_node_potential);
            model.flux[uj] = scale * sum(mmf);
            for (std::size_t t = 0; t < circuit.poles.size(); ++t) {
                const int k = circuit.poles[t];
                model.V(uj, static_cast<unsigned>(k)) =
                    j == k ? scale * (pole.turns + minus_share[t]) : disjoint_product(scale, minus_share[t]);
            }
        }
    }

    std::vector<ex> flux_squared;
    for (const auto& b : model.flux) flux_squared.push_back(GiNaC::pow(b, 2));
    GiNaC::exvector energy_terms;
    for (std::size_t j = 0; j < n; ++j) energy_terms.push_back(model.energy_diagonal[j] * flux_squared[j]);
    model.energy = GiNaC::dynallocate<GiNaC::add>(energy_terms);
    for (std::size_t k = 0; k < p; ++k) {
        GiNaC::exvector force_terms;  // F_k = -Σ_j (D_k)_jj B_j^2 (eq 13)
        for (std::size_t j = 0; j < n; ++j)
            if (!model.energy_diagonal_gradient[k][j].is_zero())
                force_terms.push_back(-model.energy_diagonal_gradient[k][j] * flux_squared[j]);
        model.force.push_back(GiNaC::dynallocate<GiNaC::add>(force_terms));
    }
    return model;
}

std::vector<GiNaC::matrix> MagneticModel::force_matrices() const {
    const GiNaC::matrix vk = V.mul(coils.K);
    std::vector<GiNaC::matrix> result;
    for (std::size_t k = 0; k < dof_count; ++k) {
        GiNaC::matrix x(static_cast<unsigned>(current_count), static_cast<unsigned>(current_count));
        for (unsigned r = 0; r < current_count; ++r) {
            for (unsigned c = r; c < current_count; ++c) {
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
