// geometry: the actuator's cross-section for the finite-element cross-check
// (ir/geometry.hpp, `ambc fem`). Read last: it is checked against the poles
// (angles, areas, nominal gaps) and the circuits the rest of the spec made.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "frontend/reader_core.hpp"
#include "ir/constant_value.hpp"

namespace ambc::spec::detail {

void SpecReader::read_geometry(const Field& field) {
    const auto map = read_map(field);
    if (!map) return;
    const SourceLocation where = location(field);
    const Fields fields = read_fields(*map, "geometry", geometry_keys);
    const auto before = diagnostics_.size();
    for (const char* key : {"rotor_radius", "pole_width", "slot_depth", "back_iron", "stack_length"})
        require(fields, key, "geometry", where);
    ir::Geometry g;
    g.where = where;
    bool ok = diagnostics_.size() == before;
    const auto length = [&](const char* key, ex& into) {
        const Field* f = fields.find(key);
        if (!f) return;
        if (const auto v = read_positive(*f, "geometry", "m")) into = *v;
        else ok = false;
    };
    length("rotor_radius", g.rotor_radius);
    length("pole_width", g.pole_width);
    length("slot_depth", g.slot_depth);
    length("back_iron", g.back_iron);
    length("stack_length", g.stack_length);
    if (const Field* f = fields.find("pole_width")) g.pole_width_where = location(*f);
    if (const Field* f = fields.find("shaft_radius")) {
        if (const auto v = read_positive(*f, "geometry", "m")) {
            g.shaft_radius = *v;
            const auto shaft = real_value(*v), rotor = real_value(g.rotor_radius);
            if (ok && shaft && rotor && *shaft >= *rotor)
                error(location(*f), fmt::format("geometry: shaft_radius ({} m) must be below rotor_radius ({} m)",
                                                format_g(*shaft), format_g(*rotor)));
        } else {
            ok = false;
        }
    }
    if (const Field* f = fields.find("coil_fill")) {
        if (const auto v = read_constant(*f)) {
            const auto fill = real_value(*v);
            if (!fill || !(*fill > 0.0 && *fill <= 0.95))
                error(location(*f), "geometry: coil_fill must be above 0 and at most 0.95 (a share of the free slot width), got " +
                                        (fill ? format_g(*fill) : std::string("a value that is not a real number")));
            else
                g.coil_fill = *v;
        } else {
            ok = false;
        }
    }
    if (!ok || diagnostics_.size() != before || !poles_complete_ || !gaps_complete_) return;

    // The 2-D model is one stator ring round one rotor: every pole needs its
    // place on the ring, and all of them one bore.
    if (actuator_.circuits.size() != 1) {
        error(where, fmt::format("geometry describes one stator ring round one rotor; the spec has {} magnetic circuits",
                                 actuator_.circuits.size()));
        return;
    }
    for (const auto& pole : actuator_.poles)
        if (!pole.angle) {
            error(where, fmt::format("geometry needs every pole's angle on the stator ring; pole {} (line {}) has none",
                                     pole.number, pole.where.line));
            return;
        }
    std::optional<double> gap0;
    std::size_t gap0_pole = 0;
    for (std::size_t k = 0; k < actuator_.poles.size(); ++k) {
        std::string undefined;
        const auto nominal = at_nominal(actuator_.poles[k].gap, undefined);
        const auto gap = nominal ? real_value(*nominal) : std::nullopt;
        if (!gap) return;  // the pole reader has said why
        if (!gap0) {
            gap0 = gap;
            gap0_pole = k;
            g.bore_radius = g.rotor_radius + *nominal;
        } else if (std::abs(*gap - *gap0) > 1e-9 * *gap0) {
            error(where, fmt::format("geometry has one bore round the rotor, but pole {}'s nominal gap ({} m) differs "
                                     "from pole {}'s ({} m)",
                                     k + 1, format_g(*gap), gap0_pole + 1, format_g(*gap0)));
            return;
        }
    }
    const double rotor = *real_value(g.rotor_radius), width = *real_value(g.pole_width);
    const double bore = rotor + *gap0;
    if (g.shaft_radius && *real_value(*g.shaft_radius) >= rotor) return;
    // Neighbouring teeth must not touch at the bore, where they are closest.
    if (width >= 2 * bore) {
        error(g.pole_width_where, fmt::format("geometry: pole_width ({} m) does not fit a bore of radius {} m",
                                              format_g(width), format_g(bore)));
        return;
    }
    const double tooth_angle = 2 * std::asin(width / (2 * bore));
    std::vector<std::pair<double, int>> angles;
    for (const auto& pole : actuator_.poles) {
        double a = std::remainder(*real_value(*pole.angle), 2 * M_PI);
        if (a < 0) a += 2 * M_PI;
        angles.emplace_back(a, pole.number);
    }
    std::sort(angles.begin(), angles.end());
    for (std::size_t k = 0; k < angles.size() && angles.size() > 1; ++k) {
        const auto& [a, number] = angles[k];
        const auto& [b, next] = angles[(k + 1) % angles.size()];
        const double between = k + 1 < angles.size() ? b - a : b + 2 * M_PI - a;
        if (between <= tooth_angle) {
            error(g.pole_width_where,
                  fmt::format("geometry: teeth of pole_width {} m overlap at the bore (radius {} m): poles {} and {} are "
                              "{:.4g} deg apart, a tooth spans {:.4g} deg",
                              format_g(width), format_g(bore), number, next, between * 180 / M_PI,
                              tooth_angle * 180 / M_PI));
            return;
        }
    }
    // What `ambc fem` meshes must be meshable in bounded time. Far from the
    // gap its elements are a sixth of the smallest of these lengths, over air
    // out to 1.15 times the stator's outer radius; in the gap they are a
    // fraction of g0 all round the bore. So the element count grows as the
    // square of (outer radius / smallest length) and as (bore / g0): bounded
    // here, a tooth of 1e-9 m or a slot of 1e9 m is an error at its value
    // instead of a gmsh that fails or never ends. radial8_fem: 4.3 and 41.
    {
        const auto where_of = [&](const char* key) {
            const Field* f = fields.find(key);
            return f ? location(*f) : where;
        };
        const double slot = *real_value(g.slot_depth), back = *real_value(g.back_iron);
        const double journal = g.shaft_radius ? rotor - *real_value(*g.shaft_radius) : rotor;
        const double outer = bore + slot + back;
        struct Length {
            const char* name;
            double value;
            SourceLocation where;
        };
        const std::vector<Length> lengths = {
            {"pole_width", width, g.pole_width_where},
            {"slot_depth", slot, where_of("slot_depth")},
            {"back_iron", back, where_of("back_iron")},
            {g.shaft_radius ? "the journal (rotor_radius - shaft_radius)" : "rotor_radius", journal,
             where_of(g.shaft_radius ? "shaft_radius" : "rotor_radius")}};
        const auto smallest = std::min_element(lengths.begin(), lengths.end(),
                                               [](const Length& a, const Length& b) { return a.value < b.value; });
        constexpr double span_limit = 50, gap_limit = 1000;
        if (outer > span_limit * smallest->value) {
            // Blame the length farthest from the bore's scale: a huge slot or
            // back iron, or else the tiny one.
            const Length* large = slot >= back ? &lengths[1] : &lengths[2];
            if (large->value / bore > bore / smallest->value)
                error(large->where,
                      fmt::format("geometry: {} of {} m makes the cross-section {} m in outer radius, more than {:g} times "
                                  "its smallest length ({}, {} m): a finite-element mesh of it would not end",
                                  large->name, format_g(large->value), format_g(outer), span_limit, smallest->name,
                                  format_g(smallest->value)));
            else
                error(smallest->where,
                      fmt::format("geometry: {} of {} m is less than 1/{:g} of the cross-section's outer radius ({} m): a "
                                  "finite-element mesh fine enough for it all over the section would not end",
                                  smallest->name, format_g(smallest->value), span_limit, format_g(outer)));
            return;
        }
        if (bore > gap_limit * *gap0) {
            error(where_of("rotor_radius"),
                  fmt::format("geometry: the bore radius ({} m) is more than {:g} times the air gap g0 ({} m): a "
                              "finite-element mesh that resolves the gap all round the bore would not end",
                              format_g(bore), gap_limit, format_g(*gap0)));
            return;
        }
    }
    // The circuit model's pole area and the cross-section's should be one.
    const double face = width * *real_value(g.stack_length);
    for (const auto& pole : actuator_.poles) {
        const auto area = real_value(pole.area);
        if (!area || std::abs(face - *area) <= 0.01 * *area) continue;
        actuator_.warnings.push_back(
            Diagnostic{g.pole_width_where,
                       fmt::format("geometry: pole_width*stack_length = {} m^2 differs from pole {}'s area {} m^2 by "
                                   "{:.3g} %: the finite-element check compares different actuators",
                                   format_g(face), pole.number, format_g(*area), 100 * (face - *area) / *area),
                       true});
    }
    actuator_.geometry = std::move(g);
}

}  // namespace ambc::spec::detail
