#include "emit/targets/power_optimal_emitter.hpp"

#include <fmt/format.h>

#include <numbers>
#include <vector>

#include "ambc/interpolation.hpp"
#include "ambc_version.hpp"
#include "emit/codegen/cxx_codegen.hpp"
#include "emit/codegen/cxx_literals.hpp"
#include "emit/codegen/template_renderer.hpp"
#include "emit/codegen/text_escape.hpp"

namespace ambc::emit {

namespace {

using kainjow::mustache::data;

// One line per node vector keeps the table readable and diffs local.
std::string braced_table(const std::vector<double>& values, std::size_t width) {
    std::string s = "{{\n";
    for (std::size_t i = 0; i < values.size(); i += width) {
        s += "    ";
        for (std::size_t c = 0; c < width; ++c) s += scalar_literal(values[i + c]) + (i + c + 1 < values.size() ? ", " : "");
        s += "\n";
    }
    return s + "}}";
}

std::string number(double v) { return fmt::format("{:.6g}", v); }

// Each node vector of `width` entries in ambc::padded_lane_count(width)
// slots, the rest 0: the layout the runtime's look-ups read whole vectors of.
std::vector<double> padded_lanes(const std::vector<double>& values, std::size_t width) {
    const std::size_t lanes = ambc::padded_lane_count(width);
    std::vector<double> out;
    out.reserve(values.size() / width * lanes);
    for (std::size_t i = 0; i < values.size(); i += width) {
        out.insert(out.end(), values.begin() + static_cast<std::ptrdiff_t>(i),
                   values.begin() + static_cast<std::ptrdiff_t>(i + width));
        out.insert(out.end(), lanes - width, 0.0);
    }
    return out;
}

// A table in the base header's currents î = K_coils'·i, node by node, and
// whether i = K_coils·î recovers every node exactly (no flux-free component
// in the optimal currents).
struct IndependentValues {
    std::vector<double> values;
    bool exact = true;
};

IndependentValues independent_values(const std::vector<double>& values, Eigen::Index sets,
                                     const Eigen::MatrixXd& independent_from_set) {
    IndependentValues out;
    for (std::size_t i = 0; i < values.size(); i += static_cast<std::size_t>(sets)) {
        const Eigen::Map<const Eigen::VectorXd> v(values.data() + i, sets);
        const Eigen::VectorXd hat = independent_from_set * v;
        if ((independent_from_set.transpose() * hat - v).norm() > 1e-12 * std::max(1.0, v.norm())) out.exact = false;
        for (Eigen::Index c = 0; c < hat.size(); ++c) out.values.push_back(hat(c));
    }
    return out;
}

// Node vectors over the coils that carry current, spread over every coil
// (a failed coil's entry 0): the header's CoilCurrents.
std::vector<double> over_all_coils(const std::vector<double>& values, const model::MagneticModel& model) {
    const auto& alive = model.coils.alive_sets;
    const std::size_t coils = model.actuator.coils.sets.size();
    std::vector<double> out;
    for (std::size_t i = 0; i < values.size(); i += alive.size()) {
        std::vector<double> node(coils, 0.0);
        for (std::size_t c = 0; c < alive.size(); ++c) node[static_cast<std::size_t>(alive[c])] = values[i + c];
        out.insert(out.end(), node.begin(), node.end());
    }
    return out;
}

// The two tables' context under `prefix`: value counts and values, padded
// (padded_lanes; the lane counts, one pair for every table, are set once).
void table_context(TemplateContext& context, const std::string& prefix, const std::vector<double>& set_values,
                   Eigen::Index sets, const model::MagneticModel& model, const solve::PowerOptimalSolution& solution) {
    const auto hat = independent_values(set_values, sets, solution.independent_from_set);
    context.set(prefix + "stores_independent", data(hat.exact));
    context.set(prefix + "stores_sets", data(!hat.exact));
    const std::size_t currents = model.current_count, coils = model.actuator.coils.sets.size();
    const auto current_values = padded_lanes(hat.values, currents);
    const auto coil_values = padded_lanes(over_all_coils(set_values, model), coils);
    context.set(prefix + "current_value_count", std::to_string(current_values.size()));
    context.set(prefix + "coil_value_count", std::to_string(coil_values.size()));
    context.set(prefix + "current_table", braced_table(current_values, ambc::padded_lane_count(currents)));
    // Equal to the last bit where K_coils selects coils (one pole a coil, no
    // series sets; a failed coil's 0 falls in the padding): one table, the
    // coil table a reference to it.
    const bool shared = current_values == coil_values;
    context.set(prefix + "coil_table_shared", data(shared));
    context.set(prefix + "coil_table_separate", data(!shared));
    if (!shared) context.set(prefix + "coil_table", braced_table(coil_values, ambc::padded_lane_count(coils)));
}

std::string braced_indices(const std::vector<int>& v) {
    std::string s = "{{";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + "}}";
}

// The flux-limited table's part of the template context.
void flux_limited_context(TemplateContext& context, const model::MagneticModel& model, const solve::PowerOptimalSolution& solution,
                          const std::string& unit) {
    context.set("flux_limited", data(solution.flux_limited.has_value()));
    if (!solution.flux_limited) return;
    const auto& t = *solution.flux_limited;
    const bool polar = t.dof_count == 2;
    context.set("fl_polar", data(polar));
    context.set("fl_line", data(!polar));
    context.set("fl_nodes", std::to_string(t.capacity.size()));
    context.set("fl_magnitudes", std::to_string(t.magnitudes));
    context.set("fl_segments", std::to_string(t.segments.size()));
    context.set("fl_capacity", braced_row(t.capacity));
    context.set("fl_inverse_capacity", braced_row(t.inverse_capacity));
    // The runtime's segment index (ambc::CapacitySegments), as solve/ built it.
    const auto& index = t.segment_index;
    const auto ints = [](const auto& v) { return std::vector<int>(v.begin(), v.end()); };
    context.set("fl_segment_start", braced_row(index.start));
    context.set("fl_segment_cells_per_unit", braced_row(index.cells_per_unit));
    context.set("fl_segment_first_node", braced_indices(ints(index.first_node)));
    context.set("fl_segment_cells", braced_indices(ints(index.cells)));
    context.set("fl_segment_bucket", braced_indices(ints(index.bucket)));
    std::string corners;
    for (std::size_t c = 0; c < t.corner_angles.size(); ++c)
        corners += (c ? ", " : "") + fmt::format("{:.4g}", t.corner_angles[c] * 180 / std::numbers::pi);
    context.set("fl_corners_text", corners.empty() ? std::string("none") : corners + " deg");
    context.set("fl_capacity_text", fmt::format("{} to {} {}", number(t.min_capacity), number(t.max_capacity), unit));
    context.set("fl_max_residual", fmt::format("{:.2g}", t.max_residual));
    context.set("fl_max_force_error", fmt::format("{:.2g}", 100 * t.max_force_error));
    context.set("fl_samples", std::to_string(t.interpolation_samples));
    context.set("fl_flux_ratio", fmt::format("{:.6f}", std::max(t.node_flux_ratio, t.sample_flux_ratio)));
    context.set("fl_layout_text",
                polar ? fmt::format("{} directions in {} segments x {} magnitudes, cubic Lagrange in (t, diamond angle)",
                                    t.capacity.size(), t.segments.size(), t.magnitudes)
                      : fmt::format("{} magnitudes towards +{} and -{} each, cubic Lagrange in t", t.magnitudes,
                                    model.actuator.dofs[0].name, model.actuator.dofs[0].name));
    table_context(context, "fl_", t.values, t.set_count, model, solution);
}

}  // namespace

GeneratedFile emit_power_optimal_header(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution) {
    const auto& a = model.actuator;
    const auto& spec = *a.power_optimal;
    const auto& t = solution.table;
    const auto& p = solution.problem;
    const bool polar = t.dof_count == 2;

    TemplateContext context;
    context.set("name", a.name);
    context.set("version", std::string(ambc::version));
    context.set("spec", text::shown_file_name(a.spec_basename));
    context.set("max_residual", fmt::format("{:.2g}", t.max_residual));
    context.set("max_force_error", fmt::format("{:.2g}", 100 * t.max_force_error));
    context.set("interpolation_samples", std::to_string(t.interpolation_samples));
    context.set("set_count", std::to_string(t.set_count));
    context.set("coil_count", std::to_string(a.coils.sets.size()));

    data set_lines{data::type::list};
    for (std::size_t c = 0; c < model.coils.alive_sets.size(); ++c) {
        const auto coil = static_cast<std::size_t>(model.coils.alive_sets[c]);
        std::string line = fmt::format("coil {}: pole{}", coil + 1, a.coils.sets[coil].members.size() > 1 ? "s" : "");
        for (const auto& member : a.coils.sets[coil].members)
            line += fmt::format(" {}{}", member.sign < 0 ? "-" : "+", a.poles[static_cast<std::size_t>(member.pole)].number);
        data d;
        d.set("line", line);
        set_lines.push_back(d);
    }
    context.set("set_lines", set_lines);

    std::string bias_text;
    switch (spec.scheme) {
        case ir::BiasScheme::nsns: bias_text = "NSNS, "; break;
        case ir::BiasScheme::nnss: bias_text = "NNSS, "; break;
        case ir::BiasScheme::linearization: bias_text = "bias column of the bias linearization (" + a.name + "_bias.hpp), "; break;
        default: break;
    }
    bias_text += "{";
    for (Eigen::Index c = 0; c < p.bias.size(); ++c) bias_text += (c ? ", " : "") + number(p.bias(c));
    context.set("bias_text", bias_text + "} A");
    context.set("weights_text", spec.weights.empty() ? std::string("identity") : std::string("as given in the spec"));

    const double h = t.force_max / (t.magnitudes - 1);
    const std::string unit = a.dofs[0].kind == ir::DofKind::rotation ? "N*m" : "N";
    context.set("force_unit", unit);
    if (polar) {
        context.set("layout_text",
                    fmt::format("polar, {} directions x {} magnitudes 0..{} {}, bicubic Hermite in (|f|, diamond angle)", t.angles,
                                t.magnitudes, number(t.force_max), unit));
        context.set("clamp_text", ", direction kept");
    } else {
        context.set("layout_text", fmt::format("{} nodes over [-{}, {}] {}, cubic Hermite", 2 * t.magnitudes - 1,
                                               number(t.force_max), number(t.force_max), unit));
        context.set("clamp_text", "");
    }
    context.set("polar", data(polar));
    context.set("line", data(!polar));
    context.set("angles", std::to_string(t.angles));
    context.set("magnitudes", std::to_string(t.magnitudes));
    context.set("node_count", std::to_string(polar ? t.angles * t.magnitudes : 2 * t.magnitudes - 1));
    context.set("force_max", scalar_literal(t.force_max));
    context.set("step", scalar_literal(h));
    const std::vector<double> bias = over_all_coils(std::vector<double>(p.bias.data(), p.bias.data() + p.bias.size()), model);
    context.set("bias", braced_row(Eigen::Map<const Eigen::VectorXd>(bias.data(), static_cast<Eigen::Index>(bias.size()))));
    context.set("current_lanes", std::to_string(ambc::padded_lane_count(model.current_count)));
    context.set("coil_lanes", std::to_string(ambc::padded_lane_count(a.coils.sets.size())));
    table_context(context, "", t.values, t.set_count, model, solution);
    flux_limited_context(context, model, solution, unit);
    return {a.name + "/" + a.name + "_power_optimal.hpp", render_template("power_optimal.hpp.mustache", context)};
}

}  // namespace ambc::emit
