// The 2-D finite-element model of one operating point: the cross-section of
// ir::Geometry in numbers, the rotor where the dofs put it and each pole's
// ampere-turns, written as a gmsh geometry and a GetDP problem from
// templates/fem_model.geo.mustache and templates/fem_magnetostatics.pro.mustache.
#pragma once

#include <string>
#include <vector>

#include "ir/actuator.hpp"

namespace ambc::fem {

// Lengths in metres, angles in radians; what the templates need, derived once.
struct CrossSection {
    std::string spec;  // file name, for the generated files' header comments
    double rotor_radius = 0, bore_radius = 0, gap = 0;
    double pole_width = 0, slot_depth = 0, back_iron = 0, stack_length = 0;
    double shaft_radius = 0;  // 0: a solid journal
    double coil_inner = 0, coil_outer = 0, coil_offset = 0, coil_width = 0;  // in a pole's frame
    double band_inner = 0, band_outer = 0;  // the force band, radii from the rotor centre
    double air_radius = 0;
    std::vector<double> pole_angles;
    std::vector<int> pole_numbers;  // 1-based, as the spec counts them

    [[nodiscard]] double coil_side_area() const { return (coil_outer - coil_inner) * coil_width; }
};

// Throws SpecError at the geometry block when the coils find no room in the
// slots. Needs actuator.geometry (the reader has checked its numbers).
CrossSection cross_section(const ir::Actuator& actuator);

struct OperatingPoint {
    std::string label;          // "nominal, bias + control x"
    double rotor_x = 0, rotor_y = 0;  // rotor centre [m]
    std::vector<double> ampere_turns;  // per pole: N_k I_k [A]
};

struct MeshOptions {
    double gap_fraction = 0.25;  // element size in the gap, in units of the gap
};

// The element sizes for a mesh option: in the gap gap_fraction*g0, elsewhere
// in proportion to the smallest of pole width, slot depth and back iron.
double size_in_gap(const CrossSection& section, const MeshOptions& mesh);
double size_far(const CrossSection& section, const MeshOptions& mesh);

std::string geo_file(const CrossSection& section, const OperatingPoint& point, const MeshOptions& mesh);
std::string pro_file(const CrossSection& section, const OperatingPoint& point, double relative_permeability);

// Where the .pro file reads each pole's gap field: mid-gap, on the circle of
// radius bore - g0/2 about the stator centre.
struct PoleProbe {
    double edge_plus_x, edge_plus_y, edge_minus_x, edge_minus_y;  // the face's edges, + counter-clockwise
    double centre_x, centre_y;
    double ux, uy;  // the pole's outward unit vector
};
PoleProbe pole_probe(const CrossSection& section, std::size_t pole);

}  // namespace ambc::fem
