#include "emit/report/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "ambc_version.hpp"
#include "emit/report/gnuplot.hpp"
#include "emit/codegen/template_renderer.hpp"
#include "emit/codegen/text_escape.hpp"

namespace ambc::emit {

namespace {

using json = nlohmann::ordered_json;
using kainjow::mustache::data;
constexpr double pi = 3.14159265358979323846;


// Figures fill the page's column (templates/report.html.mustache: 1100 px at
// most, the SVG scales down with a narrower window): drawn at 560 x 400 they
// were half its width, small beside a page some 9000 px long.
constexpr int plot_width = 1000, plot_height = 520;
constexpr int polar_width = 820, polar_height = 840;
// A figure's curves share one style each, ten styles in all (gnuplot.cpp).
constexpr std::size_t most_curves = 10;

// No grey: grey is a failed coil.
const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                         "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#393b79"};

// A number for a table cell: 4 significant digits, "–" for null.
std::string number(const json& v, const char* format = "{:.4g}") {
    if (v.is_null()) return "&ndash;";
    return fmt::format(fmt::runtime(format), v.get<double>());
}

// ---- the stator drawing ----------------------------------------------------

// Which coil set (index) drives each pole, and whether it failed.
struct PoleCoil {
    int set = -1;
    int sign = 1;
    bool failed = false;
};

std::vector<PoleCoil> pole_coils(const json& report) {
    std::vector<PoleCoil> coils(report["poles"].size());
    int index = 0;
    for (const auto& set : report["coil_sets"]) {
        for (const auto& member : set) {
            const int signed_pole = member.get<int>();
            auto& c = coils[static_cast<std::size_t>(std::abs(signed_pole) - 1)];
            c.set = index;
            c.sign = signed_pole < 0 ? -1 : 1;
        }
        ++index;
    }
    for (const auto& failed : report["failed"]) coils[static_cast<std::size_t>(failed.get<int>() - 1)].failed = true;
    return coils;
}

std::string pole_color(const PoleCoil& coil) {
    if (coil.failed) return "#bbbbbb";
    return palette[static_cast<std::size_t>(std::max(coil.set, 0)) % std::size(palette)];
}

std::string failed_cross(double x, double y) {
    return fmt::format("<path d='M{0:.1f} {1:.1f} l12 12 M{2:.1f} {1:.1f} l-12 12' stroke='#d62728' stroke-width='3'/>", x - 6,
                       y - 6, x + 6);
}

// The screen axes: the first two translation dofs (rotations when there are
// no translations), the first to the right, the second up.
std::vector<std::size_t> screen_dofs(const json& report) {
    std::vector<std::size_t> translations, rotations;
    const auto& details = report["dof_details"];
    for (std::size_t k = 0; k < details.size(); ++k)
        (details[k]["kind"].get<std::string>() == "rotation" ? rotations : translations).push_back(k);
    std::vector<std::size_t> axes = translations.empty() ? rotations : translations;
    if (axes.size() > 2) axes.resize(2);
    return axes;
}

std::string axis_arrows(double cx, double cy, double length, const json& report) {
    const auto axes = screen_dofs(report);
    std::string svg = "<defs><marker id='arrow' markerWidth='8' markerHeight='8' refX='6' refY='3' orient='auto'>"
                      "<path d='M0,0 L6,3 L0,6 z' fill='#333'/></marker></defs>";
    for (std::size_t i = 0; i < axes.size(); ++i) {
        const double dx = i == 0 ? length : 0.0, dy = i == 0 ? 0.0 : -length;
        svg += fmt::format("<line x1='{:.1f}' y1='{:.1f}' x2='{:.1f}' y2='{:.1f}' stroke='#333' stroke-width='1.5' "
                           "marker-end='url(#arrow)'/>",
                           cx, cy, cx + dx, cy + dy);
        svg += fmt::format("<text x='{:.1f}' y='{:.1f}' font-size='13' font-style='italic' fill='#333'>{}</text>",
                           cx + dx + (i == 0 ? 6 : 4), cy + dy + (i == 0 ? 4 : -4),
                           escape_html(report["dofs"][axes[i]].get<std::string>()));
    }
    return svg;
}

// Radial stators: poles drawn at their angles round the rotor.
std::string radial_stator(const json& report) {
    const auto& poles = report["poles"];
    const auto coils = pole_coils(report);
    double max_area = 0;
    for (const auto& p : poles) max_area = std::max(max_area, p["area"].get<double>());
    std::string svg = "<svg xmlns='http://www.w3.org/2000/svg' width='440' height='440' viewBox='-220 -220 440 440'>";
    svg += "<circle r='190' fill='none' stroke='#888' stroke-width='18'/>";
    svg += "<circle r='80' fill='#e8e8e8' stroke='#666'/><text x='-40' y='-50' font-size='12' fill='#555'>rotor</text>";
    for (std::size_t j = 0; j < poles.size(); ++j) {
        const double angle = poles[j]["angle"].get<double>();
        const double width = 14 + 26 * std::sqrt(poles[j]["area"].get<double>() / max_area);
        const double deg = -angle * 180 / pi;  // SVG's y axis points down
        svg += fmt::format("<g transform='rotate({:.4f})'><rect x='92' y='{:.2f}' width='90' height='{:.2f}' "
                           "fill='{}' stroke='#333'/></g>",
                           deg, -width / 2, width, pole_color(coils[j]));
        const double lx = 150 * std::cos(angle), ly = -150 * std::sin(angle);
        svg += fmt::format("<text x='{:.2f}' y='{:.2f}' text-anchor='middle' font-size='14' fill='white' "
                           "font-weight='bold'>{}</text>",
                           lx, ly + 5, j + 1);
        if (coils[j].failed) svg += failed_cross(105 * std::cos(angle), -105 * std::sin(angle));
    }
    svg += axis_arrows(0, 0, 62, report);
    return svg + "</svg>";
}

// Poles without angles (thrust bearings, horseshoes, the 3-dof actuator):
// each pole on the side of the rotor it pulls towards (−∂g/∂q at nominal, in
// the screen axes), a circuit's poles on one side joined by their iron into a
// horseshoe.
std::string side_stator(const json& report) {
    const auto& poles = report["poles"];
    const auto coils = pole_coils(report);
    const auto axes = screen_dofs(report);
    double max_area = 0;
    for (const auto& p : poles) max_area = std::max(max_area, p["area"].get<double>());
    std::vector<int> circuit_of(poles.size(), 0);
    for (std::size_t c = 0; c < report["circuits"].size(); ++c)
        for (const auto& pole : report["circuits"][c]) circuit_of[static_cast<std::size_t>(pole.get<int>() - 1)] = static_cast<int>(c);
    // Side 0 right, 1 top, 2 left, 3 bottom.
    std::map<int, std::vector<std::size_t>> by_side;
    for (std::size_t j = 0; j < poles.size(); ++j) {
        double x = 0, y = 0;
        const auto& gradient = poles[j]["gap_gradient"];
        if (!axes.empty()) x = -gradient[axes[0]].get<double>();
        if (axes.size() > 1) y = -gradient[axes[1]].get<double>();
        int side = 3;
        if (std::abs(x) > 1e-12 || std::abs(y) > 1e-12) {
            const double a = std::atan2(y, x);
            side = static_cast<int>(std::lround(a / (pi / 2))) % 4;
            if (side < 0) side += 4;
        }
        by_side[side].push_back(j);
    }
    for (auto& [side, list] : by_side)
        std::stable_sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) { return circuit_of[a] < circuit_of[b]; });
    const bool one_axis = axes.size() < 2;
    const double cx = 320, cy = 250, half_w = one_axis ? 22 : 70, half_h = one_axis ? 120 : 70;
    std::string svg = "<svg xmlns='http://www.w3.org/2000/svg' width='640' height='500' viewBox='0 0 640 500'>";
    if (one_axis)
        svg += fmt::format("<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='{:.1f}' fill='#e8e8e8' stroke='#666'/>", cx - half_w,
                           cy - half_h, 2 * half_w, 2 * half_h);
    else
        svg += fmt::format("<circle cx='{:.1f}' cy='{:.1f}' r='{:.1f}' fill='#e8e8e8' stroke='#666'/>", cx, cy, half_w);
    svg += fmt::format("<text x='{:.1f}' y='{:.1f}' font-size='12' text-anchor='middle' fill='#555'{}>{}</text>", cx, cy + 4,
                       one_axis ? fmt::format(" transform='rotate(-90 {:.1f} {:.1f})'", cx, cy + 4) : std::string(),
                       "rotor");
    for (const auto& [side, list] : by_side) {
        // Outward unit vector o and tangent t of the side, in screen coordinates (y down).
        const double ox = side == 0 ? 1 : side == 2 ? -1 : 0, oy = side == 1 ? -1 : side == 3 ? 1 : 0;
        const double tx = -oy, ty = ox;
        const double reach = (side % 2 == 0 ? half_w : half_h) + 14;  // from the centre to the pole faces
        const double spacing = 64;
        const double first = -spacing * (static_cast<double>(list.size()) - 1) / 2;
        std::map<int, std::pair<double, double>> iron;  // circuit -> tangential extent on this side
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::size_t j = list[i];
            const double along = first + spacing * static_cast<double>(i);
            const double width = 16 + 30 * std::sqrt(poles[j]["area"].get<double>() / max_area);
            // The pole: 64 long outward from its face, `width` wide.
            const double fx = cx + ox * reach + tx * along, fy = cy + oy * reach + ty * along;
            const double x0 = std::min(fx - tx * width / 2, fx + ox * 64 + tx * width / 2);
            const double y0 = std::min(fy - ty * width / 2, fy + oy * 64 + ty * width / 2);
            const double w = std::abs(ox) * 64 + std::abs(tx) * width, h = std::abs(oy) * 64 + std::abs(ty) * width;
            svg += fmt::format("<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='{:.1f}' fill='{}' stroke='#333'/>", x0, y0, w, h,
                               pole_color(coils[j]));
            svg += fmt::format("<text x='{:.1f}' y='{:.1f}' text-anchor='middle' font-size='13' fill='white' font-weight='bold'>{}</text>",
                               fx + ox * 32, fy + oy * 32 + 5, j + 1);
            // The gap beyond the iron, on the pole's own line.
            // (on the top and bottom sides one line further out per pole, so that neighbours do not overlap)
            const double stagger = side % 2 == 0 ? 0.0 : 13.0 * static_cast<double>(i);
            const double gx = fx + ox * (64 + 16 + 8), gy = fy + oy * (64 + 16 + 8 + stagger) + (side % 2 == 0 ? 4 : oy * 6 + 4);
            svg += fmt::format("<text x='{:.1f}' y='{:.1f}' text-anchor='{}' font-size='10' fill='#333'>g = {}</text>", gx, gy,
                               side == 0 ? "start" : side == 2 ? "end" : "middle", escape_html(poles[j]["gap"].get<std::string>()));
            if (coils[j].failed) svg += failed_cross(fx + ox * 20, fy + oy * 20);
            auto& extent = iron.try_emplace(circuit_of[j], along - width / 2, along + width / 2).first->second;
            extent.first = std::min(extent.first, along - width / 2);
            extent.second = std::max(extent.second, along + width / 2);
        }
        // Each circuit's iron behind its poles on this side: the back of the horseshoe.
        for (const auto& [circuit, extent] : iron) {
            const double bx = cx + ox * (reach + 64), by = cy + oy * (reach + 64);
            const double ax0 = bx + tx * extent.first, ay0 = by + ty * extent.first;
            const double ax1 = bx + tx * extent.second + ox * 16, ay1 = by + ty * extent.second + oy * 16;
            svg += fmt::format("<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='{:.1f}' fill='#999' stroke='#555'/>",
                               std::min(ax0, ax1), std::min(ay0, ay1), std::abs(ax1 - ax0), std::abs(ay1 - ay0));
            // The circuit's name along the iron, at its far end.
            svg += fmt::format("<text x='{:.1f}' y='{:.1f}' text-anchor='middle' font-size='10' fill='#333'>circuit {}</text>",
                               bx + ox * 8 + tx * (extent.second + 30), by + oy * 8 + ty * (extent.second + 14) + 4, circuit + 1);
        }
    }
    svg += axis_arrows(40, 470, 50, report);
    return svg + "</svg>";
}

std::string stator_svg(const json& report) {
    bool radial = true;
    for (const auto& p : report["poles"]) radial = radial && p.contains("angle");
    return radial ? radial_stator(report) : side_stator(report);
}

// ---- tables and sections ---------------------------------------------------

std::string matrix_table(const json& rows, const std::string& row_prefix, const std::string& col_prefix,
                         const std::vector<std::string>& row_names = {}, const std::vector<std::string>& col_names = {}) {
    if (rows.empty() || rows[0].empty()) return "<p class='note'>(empty)</p>";
    std::string html = "<table><tr><th></th>";
    for (std::size_t c = 0; c < rows[0].size(); ++c)
        html += "<th>" + (c < col_names.size() ? escape_html(col_names[c]) : col_prefix + std::to_string(c + 1)) + "</th>";
    html += "</tr>";
    for (std::size_t r = 0; r < rows.size(); ++r) {
        html += "<tr><th>" + (r < row_names.size() ? escape_html(row_names[r]) : row_prefix + std::to_string(r + 1)) + "</th>";
        for (const auto& v : rows[r]) html += "<td>" + number(v, "{:.6g}") + "</td>";
        html += "</tr>";
    }
    return html + "</table>";
}

data section(const std::string& heading, const std::string& body) {
    data d;
    d.set("heading", heading);
    d.set("body", body);
    return d;
}

// "coils 3, 4 (poles 5, 6, 4)" of a linearization case: coils by their
// number, with the poles they wind, so a series coil is never read as a pole.
std::string failed_text(const json& c) {
    const auto list = [](const json& numbers) {
        std::string s;
        for (const auto& n : numbers) s += (s.empty() ? "" : ", ") + std::to_string(n.get<int>());
        return s;
    };
    if (c["failed"].empty()) return "none";
    return list(c["failed_coils"]) + " (pole" + (c["failed"].size() > 1 ? "s " : " ") + list(c["failed"]) + ")";
}

// Bias paper §4-5: capacity per failure case, table and polar curves.
// With more feasible cases than a figure has styles, the figure draws the
// ones a designer must see: the case without failures, the worst over all
// cases in each direction (their envelope, when every case has the same
// directions), and the cases of least load capacity; its caption says which.
std::string linearization_section(const json& lin) {
    std::string html = "<table><tr><th>failed coils</th><th>feasible</th><th>c<sub>0</sub> [&radic;N]</th><th>load capacity [N]</th>"
                       "<th>multistart best [N]</th><th>limiting element</th><th>at angle [deg]</th><th>eq 27 residual</th></tr>";
    struct Drawn {
        const json* c;
        double capacity;
    };
    std::vector<Drawn> cases;
    for (const auto& c : lin["cases"]) {
        const bool feasible = c["feasible"].get<bool>();
        html += "<tr><td class='text'>" + failed_text(c) + "</td><td>" + (feasible ? "yes" : "no") + "</td>";
        if (feasible) {
            html += "<td>" + number(c["bias"]) + "</td><td>" + number(c["load_capacity"]) + "</td><td>" +
                    number(c.contains("multistart_load_capacity") ? c["multistart_load_capacity"] : c["load_capacity"]) +
                    "</td><td class='text'>" + escape_html(c["limiting"]["element"].get<std::string>()) + "</td><td>" +
                    (c["limiting"].contains("angle_deg") ? fmt::format("{:.1f}", std::round(c["limiting"]["angle_deg"].get<double>() * 10) / 10 + 0.0) : "&ndash;") + "</td><td>" +
                    number(c["residual"], "{:.2g}") + "</td></tr>";
            if (c.contains("polar") && !c["polar"].empty()) cases.push_back({&c, c["load_capacity"].get<double>()});
        } else {
            html += "<td colspan='6' class='text'>" + escape_html(c.value("reason", std::string("no linearization"))) +
                    "</td></tr>";
        }
    }
    html += "</table>";
    if (cases.empty()) return html;

    Plot polar;
    polar.title = "Load capacity per force direction (at each case's c0)";
    polar.polar = true;
    polar.y_label = "load capacity";
    polar.y_unit = "N";
    const auto curve = [](const std::string& title, const json& points) {
        PlotSeries series{title, {}, "N"};
        for (const auto& point : points) series.points.emplace_back(point[0].get<double>() * pi / 180, point[1].get<double>());
        if (!series.points.empty()) series.points.push_back(series.points.front());
        return series;
    };
    std::string which;
    if (cases.size() <= most_curves) {
        for (const auto& d : cases) polar.series.push_back(curve("failed: " + failed_text(*d.c), (*d.c)["polar"]));
        which = cases.size() == 1 ? "the one case" : "one curve per case";
    } else {
        // The envelope: the least capacity of any case in each direction.
        const json& first = (*cases.front().c)["polar"];
        bool same_directions = true;
        json envelope = first;
        for (const auto& d : cases) {
            const json& points = (*d.c)["polar"];
            if (points.size() != first.size()) {
                same_directions = false;
                break;
            }
            for (std::size_t k = 0; k < points.size(); ++k) {
                if (points[k][0].get<double>() != first[k][0].get<double>()) same_directions = false;
                envelope[k][1] = std::min(envelope[k][1].get<double>(), points[k][1].get<double>());
            }
        }
        std::vector<Drawn> order = cases;
        std::stable_sort(order.begin(), order.end(), [](const Drawn& a, const Drawn& b) { return a.capacity < b.capacity; });
        const auto base = std::find_if(cases.begin(), cases.end(), [](const Drawn& d) { return (*d.c)["failed"].empty(); });
        std::size_t room = most_curves;
        if (base != cases.end()) {
            polar.series.push_back(curve("failed: none", (*base->c)["polar"]));
            --room;
        }
        if (same_directions) {
            polar.series.push_back(curve(fmt::format("worst of all {} cases", cases.size()), envelope));
            --room;
        }
        std::size_t worst_drawn = 0;
        for (const auto& d : order) {
            if (worst_drawn == room) break;
            if (base != cases.end() && d.c == base->c) continue;
            polar.series.push_back(curve("failed: " + failed_text(*d.c), (*d.c)["polar"]));
            ++worst_drawn;
        }
        which = fmt::format("{} curves for {} feasible cases: {}{}and the {} cases of least load capacity (from {:.4g} N); "
                            "the table above lists every case",
                            polar.series.size(), cases.size(), base != cases.end() ? "the case without failures, " : "",
                            same_directions ? "the least capacity of any case in each direction, " : "", worst_drawn,
                            order.front().capacity);
    }
    html += plot_figure(polar,
                        "Largest force in each direction before any leg, back-iron or journal segment reaches B<sub>sat</sub> "
                        "(bias paper eq 33-47), " + which + "; the radius is the capacity in newtons, the angle the force "
                        "direction from the +x axis.",
                        polar_width, polar_height);
    return html;
}

// Power paper Figure 5: power against force, power-optimal beside eq 28; the
// flux-limited capacity where the spec asks for it.
std::string power_optimal_section(const json& power) {
    std::string html;
    // Watts when the coil resistance is known, the weighted current otherwise: one unit on the axis.
    const bool watts = !power["power"].empty() && power["power"][0].contains("watts");
    Plot plot;
    plot.title = "Power against force magnitude (power paper Figure 5)";
    plot.x_label = "force";
    plot.x_unit = "N";
    plot.y_label = watts ? "coil power (worst direction)" : "i'Qi (worst direction)";
    plot.y_unit = watts ? "W" : "A²";
    const std::string cost = watts ? "watts" : "cost_A2", linear = watts ? "bias_linearization_watts" : "bias_linearization_cost_A2";
    PlotSeries optimal{"power-optimal", {}, plot.y_unit}, linearization{"bias linearization, eq 28", {}, plot.y_unit};
    for (const auto& point : power["power"]) {
        optimal.points.emplace_back(point["force"].get<double>(), point[cost]["max"].get<double>());
        if (point.contains(linear)) linearization.points.emplace_back(point["force"].get<double>(), point[linear]["max"].get<double>());
    }
    plot.series.push_back(optimal);
    if (!linearization.points.empty()) plot.series.push_back(linearization);
    html += plot_figure(plot, std::string("Power-optimal inverse (continuation of eq 15 from the bias i<sub>o</sub>)") +
                                  (linearization.points.empty() ? "" : " against the bias linearization of eq 28") +
                                  (watts ? ", in watts dissipated in the coils' resistance." : ", as the weighted current i'Qi (no coil resistance in the spec)."),
                        plot_width, plot_height);
    if (power.contains("saturation") && power["saturation"].contains("directions")) {
        const auto& sat = power["saturation"];
        html += "<p>Flux-limited capacity (every pole, back-iron and journal flux held within B<sub>sat</sub>): ";
        if (power.contains("flux_limited_table")) {
            const auto& t = power["flux_limited_table"];
            html += number(t["capacity_min"]) + " N to " + number(t["capacity_max"]) + " N over the force directions";
        } else if (sat.contains("flux_limited_capacity")) {
            html += number(sat["flux_limited_capacity"]) + " N in the worst direction";
        }
        if (sat.contains("bias_linearization_capacity") && !sat["bias_linearization_capacity"].is_null())
            html += ", against " + number(sat["bias_linearization_capacity"]) + " N for the bias linearization of eq 28";
        html += ".</p>";
        Plot capacity;
        capacity.title = "Capacity per force direction";
        capacity.polar = true;
        capacity.y_label = "capacity";
        capacity.y_unit = "N";
        PlotSeries flux{"flux-limited power-optimal", {}, "N"}, lin{"bias linearization, eq 28", {}, "N"};
        for (const auto& d : sat["directions"]) {
            const double angle = d["angle_deg"].get<double>() * pi / 180;
            if (d.contains("flux_limited_capacity") && !d["flux_limited_capacity"].is_null()) {
                flux.points.emplace_back(angle, d["flux_limited_capacity"].get<double>());
            }
            if (d.contains("bias_linearization") && !d["bias_linearization"].is_null()) {
                lin.points.emplace_back(angle, d["bias_linearization"].get<double>());
            }
        }
        for (auto* s : {&flux, &lin})
            if (!s->points.empty()) {
                s->points.push_back(s->points.front());
                capacity.series.push_back(*s);
            }
        if (!capacity.series.empty())
            html += plot_figure(capacity, "Largest force per direction: the flux-limited power-optimal map against the bias "
                                          "linearization (radius in newtons, angle from the +x axis).",
                                polar_width, polar_height);
    }
    return html;
}

std::string pole_cell(const json& p) {
    const double re = p[0].get<double>(), im = p[1].get<double>();
    if (im == 0.0) return fmt::format("{:.5g}", re);
    return fmt::format("{:.5g} &plusmn; {:.5g}j", re, std::abs(im));
}

// Eigenvalues as a table: pole, damping ratio, natural frequency (conjugates once).
std::string pole_table(const json& poles) {
    std::string html = "<table><tr><th>pole [1/s]</th><th>damping ratio</th><th>natural frequency [Hz]</th></tr>";
    for (const auto& p : poles) {
        const double re = p[0].get<double>(), im = p[1].get<double>();
        if (im < 0) continue;
        const double magnitude = std::hypot(re, im);
        html += "<tr><td>" + pole_cell(p) + "</td><td>" + (magnitude > 0 ? fmt::format("{:.3g}", -re / magnitude) : "&ndash;") +
                "</td><td>" + fmt::format("{:.4g}", magnitude / (2 * pi)) + "</td></tr>";
    }
    return html + "</table>";
}

std::vector<std::string> strings(const json& list) {
    std::vector<std::string> out;
    for (const auto& v : list) out.push_back(v.is_string() ? v.get<std::string>() : std::to_string(v.get<int>()));
    return out;
}

// Dynamics paper: L, K_i, K_x, poles, the voltage limit and Bode plots, one
// figure per unit (force per command, dynamic stiffness).
std::string dynamics_section(const json& report) {
    std::string html;
    std::vector<std::string> circuits;
    for (const auto& set : report["circuit_coil_sets"]) circuits.push_back("circuit (set " + std::to_string(set.get<int>()) + ")");
    const auto dofs = strings(report["dofs"]);
    html += "<h3>Linearisation at the operating point</h3><div class='row'>";
    html += "<div><p>L, inductance of the circuits [H]</p>" + matrix_table(report["L"], "", "", circuits, circuits) + "</div>";
    html += "<div><p>K<sub>i</sub> = &part;F/&part;I per circuit [N/A]</p>" + matrix_table(report["Ki_circuits"], "", "", dofs, circuits) + "</div>";
    html += "<div><p>K<sub>x</sub> = &minus;&part;F/&part;q [N/m] (F = K<sub>i</sub> i &minus; K<sub>x</sub> q)</p>" +
            matrix_table(report["Kx"], "", "", dofs, dofs) + "</div>";
    html += "<div><p>bias currents [A]</p>" + matrix_table(json::array({report["bias_currents"]}), "", "", {"I0"}, circuits) + "</div></div>";
    if (report.contains("voltage_limit")) {
        html += "<p><b>Voltage-limited bandwidth:</b> ";
        bool first = true;
        for (const auto& v : report["voltage_limit"]) {
            html += (first ? "" : "; ") + fmt::format("a {:.3g} {} motion of {} needs more than the bus voltage above <b>{:.4g} Hz</b> "
                                                      "(the coil back-EMF E&omega;x; the paper's command-referred reading: {:.4g} Hz)",
                                                      v["amplitude"].get<double>(), "m", escape_html(v["dof"].get<std::string>()),
                                                      v["frequency_hz"].get<double>(), v["command_referred_frequency_hz"].get<double>());
            first = false;
        }
        html += ".</p>";
    }
    html += "<h3>System poles</h3><div class='row'>";
    html += "<div><p>amplifiers + coils</p>" + pole_table(report["system_poles"]["actuator"]) + "</div>";
    if (report["system_poles"].contains("plant"))
        html += "<div><p>with the rotor (open loop)</p>" + pole_table(report["system_poles"]["plant"]) + "</div>";
    html += "</div>";

    // Bode plots: one figure per unit.
    const auto& bode = report["bode"];
    const auto& frequency = bode["frequency_hz"];
    struct Figure {
        Plot magnitude, phase;
        std::string caption;
        std::vector<std::string> zero, left_out;  // responses not drawn: zero (to round-off), beyond the styles
        double largest = 0;
    };
    std::map<std::string, Figure> figures;  // by unit
    std::vector<std::string> order;
    struct Response {
        const json* r;
        std::string unit, title;
        bool command;
        double largest;
    };
    std::vector<Response> responses;
    for (const auto& response : bode["responses"]) {
        const std::string output = response["output"].get<std::string>(), input = response["input"].get<std::string>();
        if (output.rfind("F", 0) != 0) continue;  // the force responses: K_i G_a and the band-limited stiffness
        double largest = 0;
        for (const auto& m : response["magnitude"]) largest = std::max(largest, std::abs(m.get<double>()));
        const std::string unit = response.value("unit", std::string("?"));
        responses.push_back({&response, unit, output + " / " + input, input.rfind("Vref", 0) == 0, largest});
        auto [it, added] = figures.try_emplace(unit);
        if (added) order.push_back(unit);
        it->second.largest = std::max(it->second.largest, largest);
    }
    for (const auto& resp : responses) {
        const json& response = *resp.r;
        Figure& f = figures.at(resp.unit);
        if (f.magnitude.title.empty()) {
            const std::string what = resp.command ? "force per amplifier command" : "dynamic stiffness (force per displacement)";
            f.magnitude.title = "|" + what + "|";
            f.phase.title = "phase of the " + what;
            f.magnitude.x_label = f.phase.x_label = "frequency";
            f.magnitude.x_unit = f.phase.x_unit = "Hz";
            f.magnitude.y_label = resp.command ? "|F / Vref|" : "|F / q|";
            f.magnitude.y_unit = resp.unit;
            f.phase.y_label = "phase";
            f.phase.y_unit = "deg";
            f.magnitude.log_x = f.phase.log_x = true;
            f.magnitude.extra = "set logscale y\nset format y '10^{%L}'";
            f.caption = resp.command ? "Force per amplifier command: K<sub>i</sub>G<sub>a</sub>(s) (eq 22), per circuit's command."
                                     : "Dynamic stiffness: the force per displacement with the back-EMF, &minus;K<sub>x</sub>G<sub>x</sub>(s) "
                                       "for one axis (eq 22); its magnitude is |K<sub>x</sub>| at low frequency and falls with the amplifier's bandwidth.";
        }
        // A response that is zero, or round-off of zero (below 1e-9 of the
        // figure's largest: a cross term of a symmetric stator), has no place
        // on a log axis: drawn at 1e-300 it squashed the real curves.
        if (resp.largest <= 1e-9 * f.largest) {
            f.zero.push_back(resp.title);
            continue;
        }
        if (f.magnitude.series.size() == most_curves) {
            f.left_out.push_back(resp.title);
            continue;
        }
        PlotSeries m{resp.title, {}, resp.unit}, ph{resp.title, {}, "deg"};
        for (std::size_t k = 0; k < frequency.size(); ++k) {
            const double magnitude = response["magnitude"][k].get<double>();
            if (!(magnitude > 0)) continue;  // no point on a log axis
            m.points.emplace_back(frequency[k].get<double>(), magnitude);
            ph.points.emplace_back(frequency[k].get<double>(), response["phase_deg"][k].get<double>());
        }
        f.magnitude.series.push_back(m);
        f.phase.series.push_back(ph);
    }
    const auto listed = [](const std::vector<std::string>& titles) {
        std::string s;
        for (std::size_t k = 0; k < titles.size(); ++k)
            s += (k == 0 ? "" : k + 1 == titles.size() ? " and " : ", ") + escape_html(titles[k]);
        return s;
    };
    if (!order.empty()) html += "<h3>Frequency responses of the actuator</h3>";
    for (const auto& unit : order) {
        const auto& f = figures.at(unit);
        if (f.magnitude.series.empty()) continue;
        std::string notes;
        if (!f.zero.empty())
            notes += " Not drawn, zero at every frequency (below 1e-9 of the largest): " + listed(f.zero) + ".";
        if (!f.left_out.empty())
            notes += fmt::format(" Not drawn (a figure has {} styles): ", most_curves) + listed(f.left_out) + ".";
        html += plot_figure(f.magnitude, f.caption + " Magnitude." + notes, plot_width, plot_height);
        html += plot_figure(f.phase, f.caption + " Phase." + notes, plot_width, plot_height);
    }
    return html;
}

std::string margin_cell(const json& gm, const char* which) {
    const json& value = gm[std::string(which)];
    const json& db = gm[std::string(which) + "_db"];
    const json& hz = gm[std::string(which) + "_hz"];
    if (db.is_null()) return std::string(which) == "upper" ? "none" : "none (stable to zero gain)";
    return fmt::format("&times;{:.3g} ({:+.1f} dB) at {:.4g} Hz", value.get<double>(), db.get<double>(),
                       hz.is_null() ? 0.0 : hz.get<double>());
}

// The closed loop: statement, poles, margins, sensitivity with the ISO zones.
std::string closed_loop_section(const json& report) {
    const auto& cl = report["closed_loop"];
    std::string html;
    const auto& models = cl["models"];
    for (const auto& m : models) {
        const bool stable = m["stable"].get<bool>();
        html += fmt::format("<p class='{}'><b>{}, {}:</b> {}</p>", stable ? "stable" : "unstable",
                            escape_html(m["stiffness"].get<std::string>()),
                            m["domain"].get<std::string>() == "sampled"
                                ? fmt::format("sampled at {:g} Hz", 1.0 / m["sample_time"].get<double>())
                                : std::string("continuous"),
                            escape_html(m["statement"].get<std::string>()));
    }
    // What closes the loop.
    const auto dofs = strings(report["dofs"]);
    html += "<p>Sensor: ";
    for (std::size_t k = 0; k < dofs.size(); ++k) {
        const auto& bw = cl["sensor"]["bandwidth_hz"][k];
        html += (k ? "; " : "") + escape_html(dofs[k]) + " " + number(cl["sensor"]["gain"][k], "{:g}") + " V/m" +
                (bw.is_null() ? "" : ", lag at " + number(bw, "{:g}") + " Hz");
    }
    html += ". Controller (" + escape_html(cl["controller"]["domain"].get<std::string>()) + "): ";
    const auto commands = strings(cl["controller"]["commands"]);
    const auto& laws = cl["controller"]["laws"];
    bool first = true;
    for (std::size_t r = 0; r < laws.size(); ++r)
        for (std::size_t k = 0; k < laws[r].size(); ++k) {
            const std::string text = laws[r][k]["text"].get<std::string>();
            if (text == "0") continue;
            html += (first ? "" : "; ") + escape_html(commands[r]) + " = (" + escape_html(text) + ") e<sub>" + escape_html(dofs[k]) + "</sub>";
            first = false;
        }
    html += ". V<sub>ref</sub> = T u, T = " + escape_html(cl["distribution"]["rule"].get<std::string>()) + ":</p>";
    std::vector<std::string> circuits;
    for (const auto& set : report["circuit_coil_sets"]) circuits.push_back("circuit (set " + std::to_string(set.get<int>()) + ")");
    html += matrix_table(cl["distribution"]["circuits_by_commands"], "", "", circuits, commands);

    html += "<h3>Closed-loop poles</h3><div class='row'>";
    for (const auto& m : models)
        html += "<div><p>" + escape_html(m["stiffness"].get<std::string>()) + " (" + escape_html(m["domain"].get<std::string>()) +
                ")</p>" + pole_table(m["poles"]) + "</div>";
    html += "</div>";

    const auto& limits = cl["iso_14839_3"]["zone_limits"];
    html += "<h3>Stability margins at each loop break</h3><table><tr><th>model</th><th>break</th><th>gain margin (increase)</th>"
            "<th>gain margin (decrease)</th><th>phase margin</th><th>peak sensitivity</th><th>ISO 14839-3 zone</th></tr>";
    Plot sensitivity;
    sensitivity.title = "Sensitivity |S| = |1/(1 + L)| at each loop break";
    sensitivity.x_label = "frequency";
    sensitivity.x_unit = "Hz";
    sensitivity.y_label = "|S|";
    sensitivity.y_unit = "dB";
    sensitivity.log_x = true;
    Plot gain;
    gain.title = "Loop gain |L| at each loop break";
    gain.x_label = "frequency";
    gain.x_unit = "Hz";
    gain.y_label = "|L|";
    gain.y_unit = "dB";
    gain.log_x = true;
    double top = 0;
    for (const auto& m : models) {
        const std::string model = m["stiffness"].get<std::string>() + (m["domain"].get<std::string>() == "sampled" ? ", sampled" : "");
        if (m["loops"].empty())
            html += "<tr><td class='text'>" + escape_html(model) + "</td><td colspan='6' class='text'>unstable: no margins</td></tr>";
        for (const auto& b : m["loops"]) {
            html += "<tr><td class='text'>" + escape_html(model) + "</td><td class='text'>" + escape_html(b["break"].get<std::string>()) +
                    "</td><td>" + margin_cell(b["gain_margin"], "upper") + "</td><td>" + margin_cell(b["gain_margin"], "lower") +
                    "</td><td>" +
                    (b["phase_margin_deg"].is_null() ? std::string("none")
                                                     : fmt::format("{:.1f}&deg; at {:.4g} Hz", b["phase_margin_deg"].get<double>(),
                                                                   b["phase_margin_hz"].get<double>())) +
                    "</td><td>" +
                    fmt::format("{:.3g} ({:.1f} dB) at {:.4g} Hz", b["sensitivity_peak"].get<double>(), b["sensitivity_peak_db"].get<double>(),
                                b["sensitivity_peak_hz"].get<double>()) +
                    "</td><td class='zone zone-" + b["iso_14839_3_zone"].get<std::string>() + "'>" + b["iso_14839_3_zone"].get<std::string>() +
                    "</td></tr>";
            const std::string title = model + ", break at " + b["break"].get<std::string>();
            PlotSeries s{title, {}, "dB"}, g{title, {}, "dB"};
            const auto& curves = b["curves"];
            for (std::size_t i = 0; i < curves["frequency_hz"].size(); ++i) {
                const double f = curves["frequency_hz"][i].get<double>();
                s.points.emplace_back(f, 20 * std::log10(curves["sensitivity"][i].get<double>()));
                g.points.emplace_back(f, 20 * std::log10(std::max(curves["loop_gain_magnitude"][i].get<double>(), 1e-300)));
                top = std::max(top, s.points.back().second);
            }
            if (sensitivity.series.size() < 8) {
                sensitivity.series.push_back(s);
                gain.series.push_back(g);
            }
        }
    }
    html += "</table>";
    const double ab = limits["A_B"].get<double>(), bc = limits["B_C"].get<double>(), cd = limits["C_D"].get<double>();
    html += fmt::format("<p class='note'>ISO 14839-3 grades each control axis by the peak of its sensitivity function: zone A below "
                        "{:g} ({:.1f} dB), B below {:g} ({:.1f} dB), C below {:g} ({:.1f} dB), D above. A gain margin is the factor by "
                        "which the loop gain at that break may rise (or fall, for a plant unstable on its own) before a pole "
                        "reaches the stability boundary.</p>",
                        ab, 20 * std::log10(ab), bc, 20 * std::log10(bc), cd, 20 * std::log10(cd));
    if (!sensitivity.series.empty()) {
        sensitivity.levels = {{20 * std::log10(ab), fmt::format("A/B {:.1f} dB", 20 * std::log10(ab))},
                              {20 * std::log10(bc), fmt::format("B/C {:.1f} dB", 20 * std::log10(bc))},
                              {20 * std::log10(cd), fmt::format("C/D {:.1f} dB", 20 * std::log10(cd))}};
        sensitivity.extra = fmt::format("set yrange [-20:{:.3g}]\nset xrange [0.1:*]", std::max(top, 20 * std::log10(cd)) + 4);
        gain.extra = "set xrange [0.1:*]";
        html += plot_figure(sensitivity, "Sensitivity at each loop break (the other loops closed), with the ISO 14839-3 zone limits "
                                         "on its peak.",
                            plot_width, plot_height);
        gain.levels = {{0.0, "|L| = 1"}};
        html += plot_figure(gain, "Loop gain at each break: its crossings of 0 dB are the gain crossovers of the phase margin.",
                            plot_width, plot_height);
    }
    return html;
}

}  // namespace

std::string html_report(const json& report) {
    TemplateContext context;
    // The renderer escapes these for HTML (text_escape.hpp); the HTML
    // fragments (SVG, sections) go in as they are, {{{...}}}.
    context.set("name", report["name"].get<std::string>());
    context.set("title", report["title"].get<std::string>());
    context.set("version", std::string(ambc::version));
    context.set("spec", text::shown_file_name(report["spec"].get<std::string>()));
    context.set("pole_count", std::to_string(report["poles"].size()));
    context.set("coil_count", std::to_string(report["coils"].get<int>()));
    context.set("current_count", std::to_string(report["independent_currents"].get<int>()));
    std::string dofs;
    for (const auto& d : report["dofs"]) dofs += (dofs.empty() ? "" : ", ") + d.get<std::string>();
    context.set("dofs", dofs);
    context.set("stator_svg", stator_svg(report));
    context.set("stator_caption",
                "Poles coloured by coil series set; grey with a red cross: failed coil. Pole width grows with its face "
                "area. Each pole sits on the side it pulls the rotor towards; the arrows are the dofs' positive directions.");

    const auto coils = pole_coils(report);
    data rows{data::type::list};
    for (std::size_t j = 0; j < report["poles"].size(); ++j) {
        const auto& p = report["poles"][j];
        data row;
        row.set("number", std::to_string(p["number"].get<int>()));
        row.set("angle", p.contains("angle") ? fmt::format("{:.4g}", p["angle"].get<double>() * 180 / pi) : "");
        row.set("area", fmt::format("{:.4g}", p["area"].get<double>()));
        row.set("turns", fmt::format("{:g}", p["turns"].get<double>()));
        row.set("gap", p["gap"].get<std::string>());
        row.set("coil", coils[j].failed ? "failed"
                                        : fmt::format("set {} ({})", coils[j].set + 1, coils[j].sign < 0 ? "-" : "+"));
        rows.push_back(row);
    }
    context.set("pole_rows", rows);

    data sections{data::type::list};
    std::string matrices = "<p>I = K&middot;&Icirc; (eq 15): " + escape_html(report["K_basis"].get<std::string>()) +
                           "</p>" + matrix_table(report["K"], "pole ", "&icirc;");
    for (const auto& [dof, x] : report["X"].items())
        matrices += "<p>X<sub>" + escape_html(dof) + "</sub> at nominal, F = &Icirc;'X&Icirc; [N/A²] (eq 16)</p>" +
                    matrix_table(x, "", "");
    sections.push_back(section("Force model at the nominal position", matrices));
    if (report.contains("linearization"))
        sections.push_back(section("Bias linearization: load capacity per failure case", linearization_section(report["linearization"])));
    if (report.contains("power_optimal"))
        sections.push_back(section("Power-optimal inverse", power_optimal_section(report["power_optimal"])));
    if (report.contains("bode")) sections.push_back(section("Amplifier and actuator dynamics", dynamics_section(report)));
    if (report.contains("closed_loop")) sections.push_back(section("Closed loop", closed_loop_section(report)));
    context.set("sections", sections);
    return render_template("report.html.mustache", context);
}

}  // namespace ambc::emit
