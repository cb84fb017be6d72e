#include "solve/bias/bias_bank.hpp"

namespace ambc::solve {

BiasBankEntry bias_bank_entry(const ir::Actuator& actuator, const NominalModel& nominal, const Eigen::MatrixXd& S,
                              const CaseSolution& c) {
    const std::size_t sets = actuator.coils.sets.size();
    const auto p = static_cast<std::size_t>(c.W.cols() - 1);
    BiasBankEntry entry;
    for (int s : c.failed_sets) entry.failed_mask |= std::uint64_t{1} << s;
    // A coil's current is that of its first pole, signed by the pole's winding.
    const Eigen::MatrixXd I = c.K * c.W;  // pole currents per column of W
    entry.coil_bias.resize(sets);
    entry.coil_gain.assign(sets, std::vector<double>(p));
    for (std::size_t s = 0; s < sets; ++s) {
        const auto& first = actuator.coils.sets[s].members.front();
        const bool failed = (entry.failed_mask >> s) & 1u;
        const double sign = first.sign;
        entry.coil_bias[s] = failed ? 0.0 : sign * I(first.pole, 0) * c.bias;
        for (std::size_t k = 0; k < p; ++k)
            entry.coil_gain[s][k] = failed ? 0.0 : first.sign * I(first.pole, static_cast<Eigen::Index>(k + 1)) / c.bias;
    }
    const Eigen::MatrixXd Y = S * nominal.V * I;  // elements x (p+1)
    entry.flux_bias.resize(static_cast<std::size_t>(Y.rows()));
    entry.flux_gain.assign(entry.flux_bias.size(), std::vector<double>(p));
    for (Eigen::Index e = 0; e < Y.rows(); ++e) {
        entry.flux_bias[static_cast<std::size_t>(e)] = Y(e, 0) * c.bias;
        for (std::size_t k = 0; k < p; ++k)
            entry.flux_gain[static_cast<std::size_t>(e)][k] = Y(e, static_cast<Eigen::Index>(k + 1)) / c.bias;
    }
    return entry;
}

}  // namespace ambc::solve
