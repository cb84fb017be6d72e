#include "model/linearization_equations.hpp"

#include <stdexcept>

namespace ambc::model {

std::size_t LinearizationEquations::force_index(std::size_t s, std::size_t t) const {
    if (s > t) std::swap(s, t);
    // Row-major upper triangle: rows 0..s-1 hold m, m-1, …, m-s+1 entries.
    return s * coils - s * (s - 1) / 2 + (t - s);
}

const GiNaC::realsymbol& LinearizationEquations::x(std::size_t j, std::size_t s, std::size_t t) const {
    return force_symbols.at(j).at(force_index(s, t));
}

const GiNaC::realsymbol& LinearizationEquations::w(std::size_t row, std::size_t column) const {
    return unknowns.at(column * coils + row);
}

LinearizationEquations derive_linearization_equations(std::size_t coils, std::size_t dofs) {
    if (coils == 0 || dofs == 0) throw std::invalid_argument("linearization equations need at least one coil and one dof");
    LinearizationEquations eq;
    eq.coils = coils;
    eq.dofs = dofs;
    const std::size_t q = dofs + 1;
    for (std::size_t c = 0; c < q; ++c)
        for (std::size_t r = 0; r < coils; ++r)
            eq.unknowns.emplace_back("w_" + std::to_string(r) + "_" + std::to_string(c));
    for (std::size_t j = 0; j < dofs; ++j) {
        std::vector<GiNaC::realsymbol> upper;
        for (std::size_t s = 0; s < coils; ++s)
            for (std::size_t t = s; t < coils; ++t)
                upper.emplace_back("X_" + std::to_string(j) + "_" + std::to_string(s) + "_" + std::to_string(t));
        eq.force_symbols.push_back(std::move(upper));
    }

    for (std::size_t j = 0; j < dofs; ++j) {
        // (X_j W)(s, b), kept as sums: the residual and the Jacobian share them.
        std::vector<std::vector<GiNaC::ex>> xw(coils, std::vector<GiNaC::ex>(q));
        for (std::size_t s = 0; s < coils; ++s)
            for (std::size_t b = 0; b < q; ++b) {
                GiNaC::ex sum = 0;
                for (std::size_t t = 0; t < coils; ++t) sum += eq.x(j, s, t) * eq.w(t, b);
                xw[s][b] = sum;
            }
        for (std::size_t a = 0; a < q; ++a)
            for (std::size_t b = a; b < q; ++b) {
                GiNaC::ex entry = 0;
                for (std::size_t s = 0; s < coils; ++s) entry += eq.w(s, a) * xw[s][b];
                // M_j of eq 27: 1/2 at (0, j+1), zero elsewhere.
                if (a == 0 && b == j + 1) entry -= GiNaC::numeric(1, 2);
                eq.residual.push_back(entry);
            }
    }
    eq.jacobian.reserve(eq.residual.size());
    for (const auto& r : eq.residual) {
        std::vector<GiNaC::ex> row;
        row.reserve(eq.unknowns.size());
        for (const auto& u : eq.unknowns) row.push_back(r.diff(u));
        eq.jacobian.push_back(std::move(row));
    }
    return eq;
}

}  // namespace ambc::model
