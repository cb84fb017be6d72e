// What the spec's `inverse:` section asks for: the power-optimal inverse of
// Meeker & Maslen, "Power optimal solution of the magnetic inverse problem for
// heteropolar magnetic bearings": min (i − i_o)'Q(i − i_o) subject to
// i'X_j i = f_j (eq 9), tabulated over a force range.
//
// The optimisation variables are the coil-set currents: one per series set
// that is alive (ir::Coils::sets minus failed ones), the currents the
// amplifiers drive. For independent coils these are the pole currents, the
// paper's i; for the one-dof horseshoes they are the two horseshoe currents
// of eq 18. Q and i_o are given in that space because that is where resistive
// power lives.
#pragma once

#include <ginac/ginac.h>

#include <cstddef>
#include <optional>
#include <vector>

#include "ir/diagnostics.hpp"

namespace ambc::ir {

enum class BiasScheme {
    explicit_vector,  // one current per coil set, as written
    nsns,             // poles alternately north and south, magnitude each (paper §5)
    nnss,             // pairs of poles alternately north and south
    // The bias column of the bias linearization of the spec's own coils
    // (bias paper eq 28: c0·K·W_0 in set currents), scaled so that its largest
    // entry is the magnitude. The solve stage computes it; the reader only
    // checks that the spec has the linearization (iron.saturation).
    linearization,
};

// Bounds on the tables (docs/spec.md): nodes per table, and the size of the
// header that holds them, estimated at table_bytes_per_value characters per
// value (radial8_power's: 23.3), checked by the reader before solving and
// again once the flux-limited table's refinement has set its size.
inline constexpr std::size_t max_table_nodes = 100000;
inline constexpr std::size_t max_table_header_bytes = 32000000;
inline constexpr double table_bytes_per_value = 24;

struct PowerOptimalInverse {
    BiasScheme scheme = BiasScheme::nsns;
    std::vector<GiNaC::ex> bias;              // [A], one per coil set (explicit_vector only)
    std::optional<GiNaC::ex> bias_magnitude;  // [A]: every entry's (nsns, nnss), the largest entry's (linearization)
    // Q: empty means identity; otherwise set_count × set_count, symmetric positive definite.
    std::vector<std::vector<GiNaC::ex>> weights;
    GiNaC::ex force_max;      // [N] (N·m for a rotation dof): table radius
    int angles = 24;          // table directions (two-dof actuators)
    int magnitudes = 10;      // table nodes from 0 to force_max along each direction
    // Beyond the paper: also the map with |B| ≤ B_sat held as active
    // constraints past saturation, out to the bearing's capacity in every
    // direction: reported, and emitted as a second table.
    bool flux_limited = false;
    int flux_limited_angles = 48;      // cells around the circle before refinement (two dofs)
    std::optional<int> flux_limited_magnitudes;  // nodes from f = 0 to the capacity: default 24 (two dofs), 64 (one)
    SourceLocation where;
    SourceLocation bias_where;
};

}  // namespace ambc::ir
