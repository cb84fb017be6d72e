// What a spec asks of the bias linearization (bias paper §3-5, Appendix):
// how to choose the bias c0 of eq 28, how hard to search for W (eq 69-73), and
// which coil failures to solve for in advance.
#pragma once

#include <ginac/ginac.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "ir/diagnostics.hpp"

namespace ambc::ir {

struct Linearization {
    // c0 of eq 28 in sqrt(N) for the emitted (balanced) W; absent: chosen so
    // that the worst-direction load capacity is reached exactly at B_sat.
    std::optional<GiNaC::ex> bias;
    int starts = 64;         // random starts of the eq 69-73 iteration per case
    std::uint64_t seed = 1;  // same spec, same seed: same W, byte for byte
    // Further failure sets, each of 0-based pole numbers, applied on top of
    // coils.failed; `all` = every subset of the coil sets still alive.
    std::vector<std::vector<int>> faults;
    std::vector<SourceLocation> faults_where;
    bool all_faults = false;
    SourceLocation where;
};

}  // namespace ambc::ir
