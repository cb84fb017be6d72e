// The spec's controller (ir/control.hpp) as one state-space system, commands
// x dofs: each row over its least common denominator, realised and stacked.
#pragma once

#include "ir/control.hpp"
#include "solve/dynamics/state_space.hpp"

namespace ambc::solve {

StateSpace realise_controller(const ir::Controller& controller);

}  // namespace ambc::solve
