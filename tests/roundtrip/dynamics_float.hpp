// Results of tests/roundtrip/dynamics_float.cpp, which alone includes the
// generated dynamics headers under the controller-build flags.
#pragma once

#include <cstddef>
#include <vector>

namespace dynamics_float {
std::vector<double> thrust_step_float();
std::vector<double> thrust_step_double();
std::vector<double> quad4_step_float();
std::vector<double> quad4_step_double();
std::size_t quad4_algebraic_states_removed();
}  // namespace dynamics_float
