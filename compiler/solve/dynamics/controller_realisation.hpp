// The spec's controller (ir/control.hpp) as one state-space system, commands
// x dofs: each row over its least common denominator, realised and stacked.
#pragma once

#include "ir/control.hpp"
#include "solve/dynamics/state_space.hpp"

namespace ambc::solve {

StateSpace realise_controller(const ir::Controller& controller);

// How well the double coefficients of each row's common denominator d
// represent it, over the frequencies a loop runs at: the largest
// κ = Σ|d_k||x|^k / |d(x)| (the factor by which evaluating d from rounded
// coefficients loses accuracy), for x = jω, ω 1e-4 … 1e10 rad/s, or x = e^(jθ)
// on the unit circle for a law in z. A root repeated k times moves by about
// (κ eps)^(1/k) of its size, but the law (whose value is what the loop feels)
// is off by κ eps: 2 for a double pole (1 + s/2e4)^2, 1e24 at z = 1 for
// (z - 0.5)^50, whose doubles make a different law.
struct DenominatorConditioning {
    double worst = 1.0;
    double frequency = 0.0;  // ω [rad/s], or θ [rad] in z, where it is worst
    std::size_t row = 0;
};
DenominatorConditioning denominator_conditioning(const ir::Controller& controller);

}  // namespace ambc::solve
