// Example specs compiled once per test binary: the power-optimal ones solve
// tables and a flux-limited map, seconds under the sanitizers, and several
// test files use them. (An inline function's static is one object across
// translation units.)
#pragma once

#include <string>

#include "pipeline.hpp"

namespace ambc::test_examples {

inline const Compilation& radial8_power_compilation() {
    static const Compilation c = compile_spec_file(std::string(AMBC_SOURCE_DIR) + "/specs/radial8_power.yaml");
    return c;
}

// The 12-pole stator of two pole sizes (specs/radial12_alt_power.yaml).
inline const Compilation& radial12_alt_power_compilation() {
    static const Compilation c = compile_spec_file(std::string(AMBC_SOURCE_DIR) + "/specs/radial12_alt_power.yaml");
    return c;
}

}  // namespace ambc::test_examples
