#include "model/coil_basis.hpp"

#include <algorithm>

namespace ambc::model {

namespace {

using GiNaC::ex;

// Turns are almost always plain numbers, whose arithmetic GiNaC already keeps
// exact; normal() is only needed (and costly) for anything else.
ex simplified(const ex& e) { return GiNaC::is_exactly_a<GiNaC::numeric>(e) ? e : e.normal(); }

ex dot(const std::vector<ex>& a, const std::vector<ex>& b) {
    ex s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return simplified(s);
}

bool set_has_failed_coil(const ir::CoilSet& set, const std::vector<int>& failed) {
    return std::any_of(set.members.begin(), set.members.end(), [&](const ir::CoilSet::Member& m) {
        return std::find(failed.begin(), failed.end(), m.pole) != failed.end();
    });
}

}  // namespace

CoilBasis coil_basis(const ir::Actuator& actuator) {
    const auto n = static_cast<unsigned>(actuator.poles.size());
    CoilBasis basis;
    for (std::size_t s = 0; s < actuator.coils.sets.size(); ++s)
        if (!set_has_failed_coil(actuator.coils.sets[s], actuator.coils.failed_poles))
            basis.alive_sets.push_back(static_cast<int>(s));
    const auto m_sets = static_cast<unsigned>(basis.alive_sets.size());

    GiNaC::matrix k_sets(n, m_sets);
    for (unsigned c = 0; c < m_sets; ++c)
        for (const auto& member : actuator.coils.sets[static_cast<std::size_t>(basis.alive_sets[c])].members)
            k_sets(static_cast<unsigned>(member.pole), c) = member.sign;

    if (actuator.coils.null_space == ir::NullSpacePolicy::keep || m_sets == 0) {
        basis.K = k_sets;
        basis.description = "series sets and failed coils only (null space kept)";
        return basis;
    }

    // Loop-law rows of N (eq 4), circuit by circuit, expressed in set currents.
    std::vector<std::vector<ex>> rows;
    for (const auto& circuit : actuator.circuits) {
        for (std::size_t t = 0; t + 1 < circuit.poles.size(); ++t) {
            const auto a = static_cast<unsigned>(circuit.poles[t]);
            const auto b = static_cast<unsigned>(circuit.poles[t + 1]);
            std::vector<ex> row(m_sets, 0);
            for (unsigned c = 0; c < m_sets; ++c)
                row[c] = simplified(actuator.poles[a].turns * k_sets(a, c) - actuator.poles[b].turns * k_sets(b, c));
            rows.push_back(std::move(row));
        }
    }

    // Exact Gram–Schmidt without normalising until the end keeps every entry rational.
    std::vector<std::vector<ex>> orthogonal;
    for (const auto& row : rows) {
        std::vector<ex> v = row;
        for (const auto& u : orthogonal) {
            const ex coefficient = simplified(dot(row, u) / dot(u, u));
            for (unsigned c = 0; c < m_sets; ++c) v[c] = simplified(v[c] - coefficient * u[c]);
        }
        if (std::any_of(v.begin(), v.end(), [](const ex& e) { return !e.is_zero(); })) orthogonal.push_back(v);
    }

    const auto rank = static_cast<unsigned>(orthogonal.size());
    if (rank == m_sets) {
        // Every combination of the remaining currents makes flux: nothing to remove,
        // and K stays the plain selection of eq 15.
        basis.K = k_sets;
        basis.description = "series sets and failed coils (no current combination is flux-free)";
        return basis;
    }

    std::vector<ex> inverse_norm(rank);
    for (unsigned j = 0; j < rank; ++j) inverse_norm[j] = 1 / GiNaC::sqrt(dot(orthogonal[j], orthogonal[j]));
    // K = K_sets Q: every pole is in exactly one set, so row r of K is its set's
    // row of Q with the set's sign; no general matrix product needed.
    basis.K = GiNaC::matrix(n, rank);
    for (unsigned r = 0; r < n; ++r)
        for (unsigned c = 0; c < m_sets; ++c)
            if (!k_sets(r, c).is_zero())
                for (unsigned j = 0; j < rank; ++j) basis.K(r, j) = k_sets(r, c) * orthogonal[j][c] * inverse_norm[j];
    basis.removed_null_space = static_cast<int>(m_sets - rank);
    basis.description = "orthonormal Gram-Schmidt basis of the rows of N (eq 21): flux-free currents removed";
    return basis;
}

}  // namespace ambc::model
