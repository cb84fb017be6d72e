// A failure case's row of the generated bias bank (eq 28 with the currents
// the amplifiers drive): the coil currents' bias part c0·W_0 and gains W_k/c0,
// and the element flux densities B = S V K W [c0; F/c0] (eq 38-39) that the
// saturating inverse of the generated header checks. Computed here so that
// emit/targets/bias_emitter only formats.
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

#include "ir/actuator.hpp"
#include "solve/bias/fault_cases.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

struct BiasBankEntry {
    std::uint64_t failed_mask = 0;                  // bit s: coil s has failed
    std::vector<double> coil_bias;                  // per coil [A] (0 for a failed coil)
    std::vector<std::vector<double>> coil_gain;     // per coil, per dof [A/N]
    std::vector<double> flux_bias;                  // per flux element (S's rows) [T]
    std::vector<std::vector<double>> flux_gain;     // per flux element, per dof [T/N]
};

// c must be feasible (its W and c0 solved). S: the flux map of the elements
// (LinearizationResult::flux_map.S).
BiasBankEntry bias_bank_entry(const ir::Actuator& actuator, const NominalModel& nominal, const Eigen::MatrixXd& S,
                              const CaseSolution& c);

}  // namespace ambc::solve
