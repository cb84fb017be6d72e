#include "model/staged_model.hpp"

#include <map>
#include <set>
#include <utility>

#include "ir/physical_constants.hpp"
#include "model/pole_path.hpp"

namespace ambc::model {

namespace {

using GiNaC::ex;

using ir::mu0;

// The names and the chain rule over them.
class Program {
public:
    explicit Program(std::vector<NamedQuantity>& names) : names_(names) {}

    ex name(const std::string& symbol, const ex& value) {
        // A number or a bare symbol is cheaper read than named.
        if (GiNaC::is_a<GiNaC::numeric>(value) || GiNaC::is_a<GiNaC::symbol>(value)) return value;
        const GiNaC::realsymbol s(symbol);
        index_.emplace(symbol, symbols_.size());
        names_.push_back({symbol, value});
        symbols_.push_back(s);
        values_.push_back(value);
        return s;
    }

    // d e / d x, through every name e reads.
    ex derivative(const ex& e, const GiNaC::symbol& x) {
        GiNaC::exvector terms{derivative_of_parts(e, x)};
        for (std::size_t i : names_read(e)) {
            const ex inner = derivative_of_name(i, x);
            if (!inner.is_zero()) terms.push_back(e.diff(symbols_[i]) * inner);
        }
        // d(μ0 r (N I - u)) = μ0 r (N dI - du), not μ0 r N dI - μ0 r du: the
        // chain rule's terms share the factors of the product they came from.
        return GiNaC::collect_common_factors(GiNaC::ex(GiNaC::dynallocate<GiNaC::add>(terms)));
    }

private:
    std::set<std::size_t> names_read(const ex& e) const {
        std::set<std::size_t> read;
        for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
            if (GiNaC::is_a<GiNaC::symbol>(*it))
                if (auto found = index_.find(GiNaC::ex_to<GiNaC::symbol>(*it).get_name()); found != index_.end())
                    read.insert(found->second);
        return read;
    }

    // ∂e/∂x with every name held fixed (GiNaC's diff treats them as constants).
    static ex derivative_of_parts(const ex& e, const GiNaC::symbol& x) { return e.has(x) ? e.diff(x) : ex(0); }

    ex derivative_of_name(std::size_t i, const GiNaC::symbol& x) {
        const auto key = std::make_pair(i, x.get_name());
        if (auto found = derivatives_.find(key); found != derivatives_.end()) return found->second;
        const ex source = values_[i];  // a copy: naming the derivatives grows values_
        const ex value = derivative(source, x);
        const ex named = name("d_" + names_[i].symbol + "_d_" + x.get_name(), value);
        derivatives_.emplace(key, named);
        return named;
    }

    std::vector<NamedQuantity>& names_;
    std::map<std::string, std::size_t> index_;
    std::vector<GiNaC::symbol> symbols_;
    std::vector<ex> values_;
    std::map<std::pair<std::size_t, std::string>, ex> derivatives_;
};

}  // namespace

StagedModel stage(const MagneticModel& model) {
    StagedModel staged;
    Program program(staged.names);
    const ir::Actuator& a = model.actuator;
    const std::size_t n = model.pole_count, m = model.current_count, p = model.dof_count;
    const std::string prefix = "ambc_stage_";

    // Per pole, its permeance P_j and B_j per unit mmf drop mu0 P_j/A_j
    // (model/pole_path.hpp); for the ideal circuit both come from one
    // division, r_j = 1/g_j: P_j = A_j r_j, mu0 r_j.
    const bool ideal = ideal_pole_paths(a);
    std::vector<ex> current(n), permeance(n), flux_scale(n);
    for (std::size_t j = 0; j < n; ++j) {
        const std::string pole = std::to_string(j + 1);
        current[j] = program.name(prefix + "I" + pole, model.pole_currents[j]);
        const ex gap = program.name(prefix + "g" + pole, model.gaps[j]);
        if (ideal) {
            const ex inverse_gap = program.name(prefix + "r" + pole, GiNaC::pow(gap, -1));
            permeance[j] = a.poles[j].area * inverse_gap;
            flux_scale[j] = mu0() * inverse_gap;
        } else {
            permeance[j] = program.name(prefix + "P" + pole, pole_permeance(a, j, gap));
            flux_scale[j] = mu0() * permeance[j] / a.poles[j].area;
        }
    }
    staged.pole_currents = current;

    staged.flux.assign(n, 0);
    for (std::size_t c = 0; c < a.circuits.size(); ++c) {
        const std::string circuit = std::to_string(c + 1);
        GiNaC::exvector permeances, weighted_mmfs;
        for (int k : a.circuits[c].poles) {
            const auto uk = static_cast<std::size_t>(k);
            permeances.push_back(permeance[uk]);
            weighted_mmfs.push_back(permeance[uk] * a.poles[uk].turns * current[uk]);
        }
        const ex sum = program.name(prefix + "S" + circuit, GiNaC::dynallocate<GiNaC::add>(permeances));
        const ex inverse_sum = program.name(prefix + "invS" + circuit, GiNaC::pow(sum, -1));
        const ex node_potential =
            program.name(prefix + "u" + circuit, GiNaC::dynallocate<GiNaC::add>(weighted_mmfs) * inverse_sum);
        for (int j : a.circuits[c].poles) {
            const auto uj = static_cast<std::size_t>(j);
            staged.flux[uj] = program.name(prefix + "B" + std::to_string(uj + 1),
                                           flux_scale[uj] * (a.poles[uj].turns * current[uj] - node_potential));
        }
    }

    GiNaC::exvector energy_terms;
    for (std::size_t j = 0; j < n; ++j) energy_terms.push_back(model.energy_diagonal[j] * GiNaC::pow(staged.flux[j], 2));
    staged.energy = GiNaC::dynallocate<GiNaC::add>(energy_terms);

    const auto& currents = model.currents;
    std::vector<std::vector<ex>> flux_gradient(n, std::vector<ex>(m));  // dB_j/dÎ_c = (V K)_jc
    for (std::size_t j = 0; j < n; ++j)
        for (std::size_t c = 0; c < m; ++c) flux_gradient[j][c] = program.derivative(staged.flux[j], currents[c]);

    staged.current_jacobian.assign(p, std::vector<ex>(m));
    staged.position_jacobian.assign(p, std::vector<ex>(p));
    staged.force_matrices.assign(p, std::vector<std::vector<ex>>(m, std::vector<ex>(m)));
    for (std::size_t k = 0; k < p; ++k) {
        const auto& gradient = model.energy_diagonal_gradient[k];  // (D_k)_jj
        GiNaC::exvector force_terms;
        for (std::size_t j = 0; j < n; ++j)
            if (!gradient[j].is_zero()) force_terms.push_back(-gradient[j] * GiNaC::pow(staged.flux[j], 2));
        staged.force.push_back(GiNaC::dynallocate<GiNaC::add>(force_terms));
        for (std::size_t c = 0; c < m; ++c) {
            GiNaC::exvector terms;  // -2 Σ_j (D_k)_jj B_j (VK)_jc
            for (std::size_t j = 0; j < n; ++j)
                if (!gradient[j].is_zero()) terms.push_back(-2 * gradient[j] * staged.flux[j] * flux_gradient[j][c]);
            staged.current_jacobian[k][c] = GiNaC::dynallocate<GiNaC::add>(terms);
        }
        for (std::size_t l = 0; l < p; ++l)
            staged.position_jacobian[k][l] =
                program.derivative(staged.force[k], GiNaC::ex_to<GiNaC::symbol>(model.position[l]));
        for (std::size_t r = 0; r < m; ++r)
            for (std::size_t c = r; c < m; ++c) {
                GiNaC::exvector terms;  // X_k = -(VK)' D_k (VK) (eq 16)
                for (std::size_t j = 0; j < n; ++j)
                    if (!gradient[j].is_zero()) terms.push_back(-gradient[j] * flux_gradient[j][r] * flux_gradient[j][c]);
                staged.force_matrices[k][r][c] = staged.force_matrices[k][c][r] = GiNaC::dynallocate<GiNaC::add>(terms);
            }
    }
    return staged;
}

}  // namespace ambc::model
