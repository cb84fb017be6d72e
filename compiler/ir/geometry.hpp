// The cross-section of a radial actuator, for the finite-element cross-check
// (`ambc fem`, compiler/fem/): what the magnetic circuit abstracts into gaps
// and areas, given as lengths. Optional in a spec; the circuit model never
// reads it, so a spec's generated files do not depend on it.
//
// The 2-D model it describes: a rotor disc (a ring with a shaft), an air gap
// of each pole's nominal gap, a bore of radius rotor_radius + g0, one
// rectangular tooth (pole) of pole_width per pole at the pole's angle,
// reaching slot_depth from the bore to a back-iron ring of back_iron
// thickness, and each pole's coil as two conductor sides in the slots beside
// its tooth. Depth (axial) stack_length: pole area = pole_width*stack_length.
#pragma once

#include <ginac/ginac.h>

#include <optional>

#include "ir/diagnostics.hpp"

namespace ambc::ir {

struct Geometry {
    GiNaC::ex rotor_radius;   // m, > 0: the journal's outer radius
    GiNaC::ex pole_width;     // m, > 0: a tooth's tangential width
    GiNaC::ex slot_depth;     // m, > 0: a tooth's radial length, bore to back iron
    GiNaC::ex back_iron;      // m, > 0: the stator yoke's radial thickness
    GiNaC::ex stack_length;   // m, > 0: axial length of stator and rotor
    std::optional<GiNaC::ex> shaft_radius;  // m, < rotor_radius: a non-magnetic shaft inside the journal
    // Share of the free slot width at the coil's inner edge that one coil
    // side fills (0 < fill <= 0.95); the rest is clearance. Default 0.8.
    std::optional<GiNaC::ex> coil_fill;
    GiNaC::ex bore_radius;    // rotor_radius + the poles' nominal gap (derived by the reader)
    SourceLocation where;
    SourceLocation pole_width_where;
};

}  // namespace ambc::ir
