#include "fem/cross_section.hpp"

#include <fmt/format.h>
#include <kainjow/mustache.hpp>

#include <algorithm>
#include <cmath>

#include "ambc_version.hpp"
#include "emit/codegen/template_renderer.hpp"
#include "emit/codegen/text_escape.hpp"
#include "solve/nominal.hpp"

namespace ambc::fem {

namespace {

using kainjow::mustache::data;

// Shortest text that reads back as the same double.
std::string number(double v) { return fmt::format("{}", v); }

std::string tag_list(std::size_t count, int first, int step) {
    std::string s;
    for (std::size_t k = 0; k < count; ++k) s += (k ? ", " : "") + std::to_string(first + step * static_cast<int>(k));
    return s;
}

int plus_tag(std::size_t pole) { return 100 + 2 * static_cast<int>(pole); }
int minus_tag(std::size_t pole) { return 101 + 2 * static_cast<int>(pole); }

}  // namespace

CrossSection cross_section(const ir::Actuator& actuator) {
    const ir::Geometry& g = *actuator.geometry;
    CrossSection s;
    s.spec = actuator.spec_basename;
    s.rotor_radius = solve::to_double(g.rotor_radius);
    s.bore_radius = solve::to_double(g.bore_radius);
    s.gap = solve::to_double(g.bore_radius - g.rotor_radius);
    s.pole_width = solve::to_double(g.pole_width);
    s.slot_depth = solve::to_double(g.slot_depth);
    s.back_iron = solve::to_double(g.back_iron);
    s.stack_length = solve::to_double(g.stack_length);
    if (g.shaft_radius) s.shaft_radius = solve::to_double(*g.shaft_radius);
    for (const auto& pole : actuator.poles) {
        s.pole_angles.push_back(solve::to_double(*pole.angle));
        s.pole_numbers.push_back(pole.number);
    }
    // Half the smallest angle between neighbouring poles: the slot bisector
    // every coil side must stay inside.
    std::vector<double> sorted;
    for (double a : s.pole_angles) sorted.push_back(std::fmod(std::fmod(a, 2 * M_PI) + 2 * M_PI, 2 * M_PI));
    std::sort(sorted.begin(), sorted.end());
    double half_slot = M_PI;
    for (std::size_t k = 0; k < sorted.size() && sorted.size() > 1; ++k) {
        const double next = k + 1 < sorted.size() ? sorted[k + 1] : sorted[0] + 2 * M_PI;
        half_slot = std::min(half_slot, (next - sorted[k]) / 2);
    }
    half_slot = std::min(half_slot, M_PI / 2 - 1e-3);
    const double yoke_inner = s.bore_radius + s.slot_depth;
    s.coil_offset = 0.02 * s.slot_depth;
    s.coil_inner = s.bore_radius + 0.1 * s.slot_depth;
    const double fill = g.coil_fill ? solve::to_double(*g.coil_fill) : 0.8;
    // The slot is narrowest at the coil's inner edge.
    const double free_width = s.coil_inner * std::tan(half_slot) - s.pole_width / 2 - s.coil_offset;
    s.coil_width = fill * free_width;
    const double corner = yoke_inner - s.coil_offset;
    const double reach = s.pole_width / 2 + s.coil_offset + s.coil_width;
    s.coil_outer = corner > reach ? std::sqrt(corner * corner - reach * reach) : 0.0;
    if (!(free_width > 0) || !(s.coil_outer > s.coil_inner + 0.1 * s.slot_depth))
        throw SpecError(g.where, fmt::format("geometry leaves no room for the coils: the slots beside a pole_width of "
                                             "{:g} m are {:.3g} m wide at {:g} m from the centre",
                                             s.pole_width, std::max(0.0, free_width), s.coil_inner));
    s.band_inner = s.rotor_radius + 0.25 * s.gap;
    s.band_outer = s.rotor_radius + 0.75 * s.gap;
    s.air_radius = 1.15 * (yoke_inner + s.back_iron);
    return s;
}

double size_in_gap(const CrossSection& s, const MeshOptions& mesh) { return mesh.gap_fraction * s.gap; }

double size_far(const CrossSection& s, const MeshOptions& mesh) {
    return std::min({s.pole_width, s.slot_depth, s.back_iron}) / 6 * (mesh.gap_fraction / 0.25);
}

PoleProbe pole_probe(const CrossSection& s, std::size_t pole) {
    const double a = s.pole_angles[pole];
    const double ux = std::cos(a), uy = std::sin(a), tx = -uy, ty = ux;
    const double mid = s.bore_radius - s.gap / 2;
    const double along = std::sqrt(mid * mid - s.pole_width * s.pole_width / 4);
    const double half = s.pole_width / 2;
    return PoleProbe{along * ux + half * tx, along * uy + half * ty, along * ux - half * tx, along * uy - half * ty,
                     mid * ux,             mid * uy,             ux,                    uy};
}

std::string geo_file(const CrossSection& s, const OperatingPoint& point, const MeshOptions& mesh) {
    emit::TemplateContext context;
    context.set("spec", emit::text::shown_file_name(s.spec));
    context.set("version", std::string(ambc::version));
    context.set("point", point.label);
    context.set("rotor_radius", number(s.rotor_radius));
    context.set("bore_radius", number(s.bore_radius));
    context.set("gap", number(s.gap));
    context.set("pole_width", number(s.pole_width));
    context.set("slot_depth", number(s.slot_depth));
    context.set("back_iron", number(s.back_iron));
    context.set("rotor_x", number(point.rotor_x));
    context.set("rotor_y", number(point.rotor_y));
    context.set("air_radius", number(s.air_radius));
    context.set("size_gap", number(size_in_gap(s, mesh)));
    context.set("size_far", number(size_far(s, mesh)));
    context.set("size_distance", number(10 * s.gap + s.pole_width / 2));
    context.set("distance_points", std::to_string(std::max(200, static_cast<int>(2 * M_PI * s.bore_radius / size_in_gap(s, mesh)))));
    context.set("coil_inner", number(s.coil_inner));
    context.set("coil_outer", number(s.coil_outer));
    context.set("coil_offset", number(s.coil_offset));
    context.set("coil_width", number(s.coil_width));
    context.set("band_inner", number(s.band_inner));
    context.set("band_outer", number(s.band_outer));
    const bool shaft = s.shaft_radius > 0;
    if (shaft) {
        data d;
        d.set("shaft_radius", number(s.shaft_radius));
        data list{data::type::list};
        list.push_back(d);
        context.set("shaft", list);
    } else {
        context.set("shaft", data{data::type::list});
    }
    context.set("rotor_tag", std::string(shaft ? "8" : "1"));
    const std::size_t n = s.pole_angles.size();
    data poles{data::type::list};
    for (std::size_t k = 0; k < n; ++k) {
        data d;
        d.set("number", std::to_string(s.pole_numbers[k]));
        d.set("angle", number(s.pole_angles[k]));
        d.set("angle_deg", fmt::format("{:.6g}", s.pole_angles[k] * 180 / M_PI));
        d.set("tooth_tag", std::to_string(40 + static_cast<int>(k)));
        d.set("plus_tag", std::to_string(plus_tag(k)));
        d.set("minus_tag", std::to_string(minus_tag(k)));
        poles.push_back(d);
    }
    context.set("poles", poles);
    context.set("tooth_tags", tag_list(n, 40, 1));
    context.set("coil_tags", tag_list(2 * n, 100, 1));
    // Outside the yoke, the bore with its slots, the film between rotor and band, and the shaft.
    context.set("expected_air_pieces", std::to_string(shaft ? 4 : 3));
    return emit::render_template("fem_model.geo.mustache", context);
}

std::string pro_file(const CrossSection& s, const OperatingPoint& point, double relative_permeability) {
    emit::TemplateContext context;
    context.set("spec", emit::text::shown_file_name(s.spec));
    context.set("version", std::string(ambc::version));
    context.set("point", point.label);
    context.set("relative_permeability", number(relative_permeability));
    context.set("stack_length", number(s.stack_length));
    context.set("rotor_x", number(point.rotor_x));
    context.set("rotor_y", number(point.rotor_y));
    context.set("band_inner", number(s.band_inner));
    context.set("band_outer", number(s.band_outer));
    context.set("coil_side_area", number(s.coil_side_area()));
    const std::size_t n = s.pole_angles.size();
    context.set("plus_tags", tag_list(n, 100, 2));
    context.set("minus_tags", tag_list(n, 101, 2));
    data poles{data::type::list};
    for (std::size_t k = 0; k < n; ++k) {
        const PoleProbe p = pole_probe(s, k);
        data d;
        d.set("plus_tag", std::to_string(plus_tag(k)));
        d.set("minus_tag", std::to_string(minus_tag(k)));
        d.set("ampere_turns", number(point.ampere_turns.at(k)));
        d.set("edge_plus_x", number(p.edge_plus_x));
        d.set("edge_plus_y", number(p.edge_plus_y));
        d.set("edge_minus_x", number(p.edge_minus_x));
        d.set("edge_minus_y", number(p.edge_minus_y));
        d.set("centre_x", number(p.centre_x));
        d.set("centre_y", number(p.centre_y));
        poles.push_back(d);
    }
    context.set("poles", poles);
    return emit::render_template("fem_magnetostatics.pro.mustache", context);
}

}  // namespace ambc::fem
