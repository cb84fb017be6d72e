#include "emit/power_optimal_emitter.hpp"

#include <fmt/format.h>

#include "ambc_version.hpp"
#include "emit/cxx_codegen.hpp"
#include "emit/template_renderer.hpp"

namespace ambc::emit {

namespace {

using kainjow::mustache::data;

std::string literal(double value) { return "T(" + cxx_literal(value) + ")"; }

std::string braced(const Eigen::VectorXd& v) {
    std::string s = "{{";
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + literal(v(i));
    return s + "}}";
}

std::string braced_matrix(const Eigen::MatrixXd& m) {
    std::string s = "{{\n";
    for (Eigen::Index r = 0; r < m.rows(); ++r)
        s += "    " + braced(m.row(r).transpose()) + (r + 1 < m.rows() ? ",\n" : "\n");
    return s + "}}";
}

// One line per node vector keeps the table readable and diffs local.
std::string braced_table(const solve::PowerOptimalTable& t) {
    std::string s = "{{\n";
    const auto sets = static_cast<std::size_t>(t.set_count);
    for (std::size_t i = 0; i < t.values.size(); i += sets) {
        s += "    ";
        for (std::size_t c = 0; c < sets; ++c) s += literal(t.values[i + c]) + (i + c + 1 < t.values.size() ? ", " : "");
        s += "\n";
    }
    return s + "}}";
}

std::string number(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

GeneratedFile emit_power_optimal_header(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution) {
    const auto& a = model.actuator;
    const auto& spec = *a.power_optimal;
    const auto& t = solution.table;
    const auto& p = solution.problem;
    const bool polar = t.dof_count == 2;

    data context;
    context.set("name", a.name);
    context.set("version", std::string(ambc::version));
    context.set("spec", a.spec_basename);
    context.set("max_residual", fmt::format("{:.2g}", t.max_residual));
    context.set("set_count", std::to_string(t.set_count));

    data set_lines{data::type::list};
    for (std::size_t c = 0; c < model.coils.alive_sets.size(); ++c) {
        std::string line = fmt::format("i[{}]: pole coils", c);
        for (const auto& member : a.coils.sets[static_cast<std::size_t>(model.coils.alive_sets[c])].members)
            line += fmt::format(" {}{}", member.sign < 0 ? "-" : "+", member.pole + 1);
        data d;
        d.set("line", line);
        set_lines.push_back(d);
    }
    context.set("set_lines", set_lines);

    std::string bias_text;
    switch (spec.scheme) {
        case ir::BiasScheme::nsns: bias_text = "NSNS, "; break;
        case ir::BiasScheme::nnss: bias_text = "NNSS, "; break;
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
                    fmt::format("polar, {} directions x {} magnitudes 0..{} {}, bicubic Hermite in (|f|, angle)", t.angles,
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
    context.set("force_max", literal(t.force_max));
    context.set("step", literal(h));
    context.set("bias", braced(p.bias));
    context.set("independent_from_set", braced_matrix(solution.independent_from_set));
    context.set("value_count", std::to_string(t.values.size()));
    context.set("table", braced_table(t));
    return {a.name + "/" + a.name + "_power_optimal.hpp", render_template("power_optimal.hpp.mustache", context)};
}

}  // namespace ambc::emit
