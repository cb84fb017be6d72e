#include "emit/html_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "ambc_version.hpp"
#include "emit/gnuplot.hpp"
#include "emit/template_renderer.hpp"

namespace ambc::emit {

namespace {

using json = nlohmann::ordered_json;
using kainjow::mustache::data;
constexpr double pi = 3.14159265358979323846;

std::string escape_html(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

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

// Radial stators: poles drawn at their angles round the rotor. Poles without
// angles (thrust bearings, horseshoes, the 3-dof actuator): a row per circuit.
std::string stator_svg(const json& report) {
    const auto& poles = report["poles"];
    const auto coils = pole_coils(report);
    bool radial = true;
    double max_area = 0;
    for (const auto& p : poles) {
        radial = radial && p.contains("angle");
        max_area = std::max(max_area, p["area"].get<double>());
    }
    std::string svg;
    auto failed_cross = [](double x, double y) {
        return fmt::format("<path d='M{0} {1} l12 12 M{2} {1} l-12 12' stroke='#d62728' stroke-width='3'/>", x - 6,
                           y - 6, x + 6);
    };
    if (radial) {
        svg = "<svg xmlns='http://www.w3.org/2000/svg' width='420' height='420' viewBox='-210 -210 420 420'>";
        svg += "<circle r='190' fill='none' stroke='#888' stroke-width='18'/>";
        svg += "<circle r='80' fill='#e8e8e8' stroke='#666'/><text y='4' text-anchor='middle' font-size='12'>rotor</text>";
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
    } else {
        const auto& circuits = report["circuits"];
        const double height = 80.0 + 90.0 * static_cast<double>(circuits.size());
        svg = fmt::format("<svg xmlns='http://www.w3.org/2000/svg' width='640' height='{0}' viewBox='0 0 640 {0}'>",
                          height);
        double y = 30;
        for (std::size_t c = 0; c < circuits.size(); ++c) {
            const auto& members = circuits[c];
            const double span = 600.0 / static_cast<double>(members.size());
            svg += fmt::format("<rect x='10' y='{:.1f}' width='620' height='20' fill='#999'/>", y);
            svg += fmt::format("<text x='16' y='{:.1f}' font-size='11' fill='white'>circuit {} (stator iron)</text>",
                               y + 14, c + 1);
            for (std::size_t t = 0; t < members.size(); ++t) {
                const int pole = members[t].get<int>();
                const double x = 20 + span * static_cast<double>(t) + span / 2;
                const double width = 16 + 40 * std::sqrt(poles[static_cast<std::size_t>(pole - 1)]["area"].get<double>() / max_area);
                svg += fmt::format("<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='40' fill='{}' stroke='#333'/>",
                                   x - width / 2, y + 20, width, pole_color(coils[static_cast<std::size_t>(pole - 1)]));
                svg += fmt::format("<text x='{:.1f}' y='{:.1f}' text-anchor='middle' font-size='13' fill='white' "
                                   "font-weight='bold'>{}</text>",
                                   x, y + 45, pole);
                svg += fmt::format("<text x='{:.1f}' y='{:.1f}' text-anchor='middle' font-size='10'>{}</text>", x,
                                   y + 74, escape_html(poles[static_cast<std::size_t>(pole - 1)]["gap"].get<std::string>()));
                if (coils[static_cast<std::size_t>(pole - 1)].failed) svg += failed_cross(x, y + 30);
            }
            y += 90;
        }
        svg += fmt::format("<rect x='10' y='{:.1f}' width='620' height='14' fill='#ccc'/>"
                           "<text x='16' y='{:.1f}' font-size='10'>rotor (gaps above it, at nominal)</text>",
                           y + 2, y + 12);
    }
    return svg + "</svg>";
}

std::string matrix_table(const json& rows, const std::string& row_prefix, const std::string& col_prefix) {
    std::string html = "<table><tr><th></th>";
    if (rows.empty()) return "<p class='note'>(empty)</p>";
    for (std::size_t c = 0; c < rows[0].size(); ++c) html += fmt::format("<th>{}{}</th>", col_prefix, c + 1);
    html += "</tr>";
    for (std::size_t r = 0; r < rows.size(); ++r) {
        html += fmt::format("<tr><th>{}{}</th>", row_prefix, r + 1);
        for (const auto& v : rows[r]) html += fmt::format("<td>{:.6g}</td>", v.get<double>());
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

}  // namespace

std::string html_report(const json& report) {
    data context;
    context.set("name", escape_html(report["name"].get<std::string>()));
    context.set("title", escape_html(report["title"].get<std::string>()));
    context.set("version", std::string(ambc::version));
    context.set("spec", escape_html(report["spec"].get<std::string>()));
    context.set("pole_count", std::to_string(report["poles"].size()));
    context.set("coil_count", std::to_string(report["coils"].get<int>()));
    std::string dofs;
    for (const auto& d : report["dofs"]) dofs += (dofs.empty() ? "" : ", ") + d.get<std::string>();
    context.set("dofs", escape_html(dofs));
    context.set("stator_svg", stator_svg(report));
    context.set("stator_caption",
                "Poles coloured by coil series set; grey with a red cross: failed coil. Pole width grows with its "
                "face area.");

    const auto coils = pole_coils(report);
    data rows{data::type::list};
    for (std::size_t j = 0; j < report["poles"].size(); ++j) {
        const auto& p = report["poles"][j];
        data row;
        row.set("number", std::to_string(p["number"].get<int>()));
        row.set("angle", p.contains("angle") ? fmt::format("{:.4g}", p["angle"].get<double>() * 180 / pi) : "");
        row.set("area", fmt::format("{:.4g}", p["area"].get<double>()));
        row.set("turns", fmt::format("{:g}", p["turns"].get<double>()));
        row.set("gap", escape_html(p["gap"].get<std::string>()));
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
    context.set("sections", sections);
    return render_template("report.html.mustache", context);
}

}  // namespace ambc::emit
