// The actuator IR: what a validated spec says, with every expression exact.
//
// The spec reader produces it; the model stage reads it and nothing else. All
// expressions are GiNaC expressions in the dof symbols only: parameters, `pi`,
// `deg`, `mu0` and a ring pole's `theta` are already substituted by their
// exact values (rationals, Pi, cos(7/18*Pi), ...), so the model can simplify
// exactly and never sees a floating-point literal.
#pragma once

#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "ir/diagnostics.hpp"
#include "ir/electrical.hpp"
#include "ir/geometry.hpp"
#include "ir/linearization.hpp"
#include "ir/inverse.hpp"

namespace ambc::ir {

enum class DofKind { translation, rotation };

struct Parameter {
    std::string name;
    GiNaC::ex value;          // exact
    std::string source_text;  // as written in the spec
    SourceLocation where;
};

struct Dof {
    std::string name;
    GiNaC::realsymbol symbol;  // the one symbol every gap expression uses for this dof
    GiNaC::ex nominal;         // exact nominal value (default 0)
    DofKind kind = DofKind::translation;
    SourceLocation where;
};

struct Pole {
    int number = 0;                // 1-based, as the papers and the spec count poles
    std::string label;             // optional user label, empty if none
    std::optional<GiNaC::ex> angle;  // radians, exact; absent for poles without an orientation
    GiNaC::ex gap;                 // g(q) in metres, exact, in dof symbols only
    GiNaC::ex area;                // m^2, exact, > 0
    GiNaC::ex turns;               // exact, > 0
    std::string gap_source;        // the gap expression as the user wrote it
    SourceLocation where;
    SourceLocation gap_where;
};

// Flux path segments of one circuit's stator back iron or rotor journal
// (eq 34-38). Segment k joins pole k and pole k+1 of the circuit, cyclically,
// so a circuit of n > 2 poles has n segments; a two-pole circuit (a horseshoe)
// has one.
struct IronPath {
    std::vector<GiNaC::ex> areas;    // m^2, one per segment, > 0
    std::vector<GiNaC::ex> lengths;  // m, one per segment, > 0 (1 each when the spec gives none)
    bool lengths_given = false;      // false: the flux map takes each segment's arc between its poles' angles
    SourceLocation where;
};

// Poles that share one stator and one rotor iron path: Ampere's law around any
// loop through two of its poles and flux conservation at its nodes (eq 1-3).
struct Circuit {
    std::vector<int> poles;  // 0-based indices into Actuator::poles, in stator order
    std::optional<IronPath> back_iron;
    std::optional<IronPath> journal;
    SourceLocation where;

    [[nodiscard]] std::size_t segment_count() const { return poles.size() > 2 ? poles.size() : 1; }
};

// One independent current driving a set of pole coils in series (the K of eq 15-16).
struct CoilSet {
    struct Member {
        int pole = 0;   // 0-based pole index
        int sign = 1;   // +1 or -1: reverse series
    };
    std::vector<Member> members;
    SourceLocation where;
};

enum class NullSpacePolicy {
    remove,  // K spans the complement of the currents that make no flux (eq 21)
    keep,    // K as the series sets and failures give it
};

struct Coils {
    // Independent currents in order. The reader fills it: poles named in no
    // set get a coil of their own, so this list is always complete.
    std::vector<CoilSet> sets;
    std::vector<int> failed_poles;  // 0-based; a set containing one of them carries no current
    std::vector<SourceLocation> failed_where;
    NullSpacePolicy null_space = NullSpacePolicy::remove;
    // Resistance of one pole's coil [ohm]; a series set's circuit is the sum of
    // its members. Absent when the spec gives none (no watts, no electrical model).
    std::optional<GiNaC::ex> resistance;
};

struct Iron {
    std::optional<GiNaC::ex> saturation;  // B_sat in tesla, > 0
    // Relative permeability of the stator and rotor iron (linear). Absent:
    // ideal iron (mu_r -> infinity), the papers' circuit, and no path below.
    std::optional<GiNaC::ex> permeability;
    // With a permeability, one entry per pole: the iron that pole's flux
    // crosses in series with its gap (its leg and its share of back iron and
    // journal), as a length [m] and a cross-section [m^2] (the pole area
    // unless the spec gives one). See model/pole_path.hpp.
    std::vector<GiNaC::ex> path_lengths;
    std::vector<GiNaC::ex> path_areas;
    SourceLocation where;
};

// Fringing: flux that leaves a pole's flanks near its face and crosses to
// the rotor beside it, a permeance in parallel with the face's A/g that
// grows as the gap closes (model/pole_path.hpp).
struct Fringing {
    GiNaC::ex factor;                // dimensionless, >= 0: 0 is no fringing, 1 the textbook edge permeance
    std::vector<GiNaC::ex> widths;   // m, per pole: the face's tangential width
    std::vector<GiNaC::ex> lengths;  // m, per pole: the face's axial length (the stack)
    std::vector<GiNaC::ex> reaches;  // m, per pole: how far from each edge the fringe reaches
    // The two edges across the stack's ends fringe too. Only `ambc fem`'s
    // fit clears it: its 2-D cross-section has no stack ends.
    bool stack_ends = true;
    SourceLocation where;
};

// Slot leakage: a permeance [H = Wb/A] between each two neighbouring poles
// of a circuit, driven by the difference of their coils' mmf; its flux
// links the coils and loads the legs but never crosses a gap.
struct Leakage {
    GiNaC::ex permeance;
    SourceLocation where;
};

struct Actuator {
    std::string name;         // C++ identifier: namespace ambc::<name>
    std::string title;        // one line of description, may be empty
    std::string spec_file;    // the file name as given on the command line (for messages only)
    std::string spec_basename;  // file name without directories: printed in generated headers
    SourceLocation where;     // the spec's top-level map (its first key): where a missing key is reported
    std::vector<Parameter> parameters;
    std::vector<Dof> dofs;
    std::vector<Pole> poles;
    std::vector<Circuit> circuits;
    Coils coils;
    Iron iron;
    std::optional<Fringing> fringing;
    std::optional<Leakage> leakage;
    std::optional<Electrical> electrical;  // amplifier, operating point, eddy currents, plant
    // Present when the spec has iron.saturation or a `linearization`/`faults` key.
    std::optional<Linearization> linearization;
    std::optional<PowerOptimalInverse> power_optimal;  // the spec's `inverse: {kind: power_optimal}`
    std::optional<Geometry> geometry;  // the cross-section for `ambc fem` (ir/geometry.hpp); no effect on the model
    // What the reader found suspicious but not wrong (two poles in one place),
    // in file order; the driver prints them for check, report and compile alike.
    std::vector<Diagnostic> warnings;
};

}  // namespace ambc::ir
