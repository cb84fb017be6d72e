#include "emit/targets/header_emitter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "ambc_version.hpp"
#include "emit/codegen/canonical_printer.hpp"
#include "emit/codegen/circuit_terms_text.hpp"
#include "emit/codegen/cxx_codegen.hpp"
#include "emit/codegen/cxx_literals.hpp"
#include "emit/io/output_plan.hpp"
#include "emit/codegen/template_renderer.hpp"
#include "emit/codegen/text_escape.hpp"
#include "model/staged_model.hpp"

namespace ambc::emit {

namespace {

using GiNaC::ex;
using kainjow::mustache::data;

std::string degrees_text(double radians) { return fmt::format("{:g} deg", radians * 180.0 / 3.14159265358979323846); }

// Maps the model's symbols to the C++ that reads them inside a generated function.
std::map<std::string, std::string> symbol_texts(const model::MagneticModel& model) {
    std::map<std::string, std::string> names;
    for (const auto& dof : model.actuator.dofs) names[dof.name] = "position[dof::" + dof.name + "]";
    for (std::size_t k = 0; k < model.currents.size(); ++k)
        names[model.currents[k].get_name()] = "currents[" + std::to_string(k) + "]";
    return names;
}

// One function body: structural zeros are left to the zero-initialised result,
// and a parameter the outputs never read is marked used (-Wunused-parameter).
// The staged model's names are bound, so each is computed once per function.
std::string body(const model::MagneticModel& model, const model::StagedModel& staged, std::vector<Output> outputs,
                 bool takes_currents, bool takes_position) {
    std::vector<Output> nonzero;
    for (auto& out : outputs)
        if (!out.value.is_zero()) nonzero.push_back(std::move(out));
    std::vector<Binding> bindings;
    for (const auto& name : staged.names) bindings.push_back({name.symbol, name.value});
    std::set<std::string> read;
    CodegenOptions options;
    for (const auto& current : model.currents) options.symbol_order.push_back(current.get_name());
    for (const auto& dof : model.actuator.dofs) options.symbol_order.push_back(dof.name);
    std::string code = emit_straight_line(bindings, nonzero, symbol_texts(model), options, &read);
    const auto reads_any = [&](const std::vector<ex>& symbols) {
        for (const auto& s : symbols)
            if (read.count(GiNaC::ex_to<GiNaC::symbol>(s).get_name()) > 0) return true;
        return false;
    };
    std::string text;
    const std::vector<ex> currents(model.currents.begin(), model.currents.end());
    if (takes_currents && !reads_any(currents)) text += "    static_cast<void>(currents);\n";
    if (takes_position && !reads_any(model.position)) text += "    static_cast<void>(position);\n";
    text += code;
    if (!text.empty() && text.back() == '\n') text.pop_back();  // the template supplies the line break
    return text;
}

std::string index1(std::size_t i) { return "result[" + std::to_string(i) + "]"; }
std::string index2(std::size_t i, std::size_t j) { return index1(i) + "[" + std::to_string(j) + "]"; }
std::string index3(std::size_t i, std::size_t j, std::size_t k) { return index2(i, j) + "[" + std::to_string(k) + "]"; }

data pole_lines(const model::MagneticModel& model, const solve::NominalModel& nominal) {
    data lines{data::type::list};
    for (std::size_t j = 0; j < model.pole_count; ++j) {
        const auto& pole = model.actuator.poles[j];
        std::string line = fmt::format("{:>2}", pole.number);
        if (pole.angle) line += fmt::format("  angle {:<9}", degrees_text(solve::to_double(*pole.angle)));
        line += fmt::format("  area {:g} m^2  turns {:g}  gap {} (nominal {:g} m)", solve::to_double(pole.area),
                            solve::to_double(pole.turns), canonical_text(pole.gap),
                            nominal.gaps(static_cast<Eigen::Index>(j)));
        if (!pole.label.empty()) line += "  [" + pole.label + "]";
        data d;
        d.set("line", line);
        lines.push_back(d);
    }
    return lines;
}

std::string circuits_text(const model::MagneticModel& model) {
    std::string s;
    for (const auto& circuit : model.actuator.circuits) {
        s += s.empty() ? "" : ", ";
        s += "{";
        for (std::size_t t = 0; t < circuit.poles.size(); ++t)
            s += (t ? " " : "") + std::to_string(circuit.poles[t] + 1);
        s += "}";
    }
    return s;
}

// A coil carries no current when one of its poles' windings failed (it is not among the basis' alive sets).
bool coil_failed(const model::MagneticModel& model, std::size_t coil) {
    const auto& alive = model.coils.alive_sets;
    return std::find(alive.begin(), alive.end(), static_cast<int>(coil)) == alive.end();
}

std::string emit_failed_flag(const model::MagneticModel& model, std::size_t coil) {
    return coil_failed(model, coil) ? "true" : "false";
}

// One line per coil: its poles with their series signs, and whether it failed.
data coil_lines(const model::MagneticModel& model) {
    const auto& a = model.actuator;
    data lines{data::type::list};
    for (std::size_t s = 0; s < a.coils.sets.size(); ++s) {
        std::string line = fmt::format("coil {}: pole{}", s + 1, a.coils.sets[s].members.size() > 1 ? "s" : "");
        for (const auto& member : a.coils.sets[s].members)
            line += fmt::format(" {}{}", member.sign < 0 ? "-" : "+", a.poles[static_cast<std::size_t>(member.pole)].number);
        if (coil_failed(model, s)) line += "  (failed: carries no current)";
        data d;
        d.set("line", line);
        lines.push_back(d);
    }
    return lines;
}

}  // namespace

namespace {

// result[r] = Σ_k m(r, k)·x[k], one statement per output, over the nonzero
// entries in the order of k: what the dense loop over m computes (adding a
// product by zero changes nothing, one by ±1 is exact) without those
// products. K_coils is a selection of coils or the Gram-Schmidt basis of
// eq 21, zero below its subdiagonal, so most of a dense product is zeros.
std::string sparse_product_body(const Eigen::MatrixXd& m, const std::string& x) {
    std::string body;
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        std::string sum;
        for (Eigen::Index k = 0; k < m.cols(); ++k) {
            const double v = m(r, k);
            if (v == 0.0) continue;
            const std::string entry = fmt::format("{}[{}]", x, k);
            const std::string term = v == 1.0 ? entry : v == -1.0 ? "-" + entry : scalar_literal(v) + " * " + entry;
            sum += sum.empty() ? term : v == -1.0 ? " - " + entry : " + " + term;
        }
        if (!sum.empty()) body += fmt::format("{}    result[{}] = {};", body.empty() ? "" : "\n", r, sum);
    }
    return body;
}

}  // namespace

GeneratedFile emit_header(const model::MagneticModel& model, const solve::NominalModel& nominal) {
    const auto& a = model.actuator;
    const std::size_t n = model.pole_count, m = model.current_count, p = model.dof_count;

    TemplateContext context;
    context.set("name", a.name);
    context.set("title", a.title.empty() ? std::string("actuator model") : a.title);
    context.set("version", std::string(ambc::version));
    context.set("spec", text::shown_file_name(a.spec_basename));
    std::string companions;
    for (const auto& file : output_files(a))
        if (file != a.name + "/" + a.name + ".hpp")
            companions += (companions.empty() ? "" : ", ") + std::filesystem::path(file).filename().string();
    context.set("companions", companions);
    context.set("pole_count", std::to_string(n));
    context.set("coil_count", std::to_string(a.coils.sets.size()));
    context.set("current_count", std::to_string(m));
    context.set("dof_count", std::to_string(p));
    context.set("poles", pole_lines(model, nominal));
    context.set("circuits", circuits_text(model));
    data circuit_terms{data::type::list};
    for (const auto& line : circuit_terms_lines(a)) {
        data d;
        d.set("line", line);
        circuit_terms.push_back(d);
    }
    context.set("circuit_terms", circuit_terms);
    context.set("coil_basis", model.coils.description);
    context.set("coil_lines", coil_lines(model));

    data dofs{data::type::list};
    Eigen::VectorXd nominal_position(static_cast<Eigen::Index>(p));
    for (std::size_t k = 0; k < p; ++k) {
        data d;
        d.set("name", a.dofs[k].name);
        d.set("index", std::to_string(k));
        d.set("kind", a.dofs[k].kind == ir::DofKind::rotation ? "rotation [rad]; its force is a torque [N*m]"
                                                               : "translation [m]; its force in [N]");
        dofs.push_back(d);
        nominal_position(static_cast<Eigen::Index>(k)) = solve::to_double(a.dofs[k].nominal);
    }
    context.set("dofs", dofs);
    context.set("nominal_position", braced_row(nominal_position));

    Eigen::VectorXd area(static_cast<Eigen::Index>(n)), turns(static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < n; ++j) {
        area(static_cast<Eigen::Index>(j)) = solve::to_double(a.poles[j].area);
        turns(static_cast<Eigen::Index>(j)) = solve::to_double(a.poles[j].turns);
    }
    context.set("pole_area", braced_row(area));
    context.set("pole_turns", braced_row(turns));
    context.set("K", braced_matrix(nominal.K, ""));
    const Eigen::MatrixXd k_coils = solve::coil_currents_matrix(model, nominal);
    context.set("K_coils", braced_matrix(k_coils, ""));
    context.set("coil_currents_body", sparse_product_body(k_coils, "currents"));
    context.set("independent_currents_body", sparse_product_body(k_coils.transpose(), "coil"));
    {
        std::vector<std::string> coil_of_pole(n), pole_sign(n), coil_failed;
        for (std::size_t s = 0; s < a.coils.sets.size(); ++s) {
            for (const auto& member : a.coils.sets[s].members) {
                coil_of_pole[static_cast<std::size_t>(member.pole)] = std::to_string(s);
                pole_sign[static_cast<std::size_t>(member.pole)] = member.sign < 0 ? "-1" : "1";
            }
            coil_failed.push_back(emit_failed_flag(model, s));
        }
        const auto braced_list = [](const std::vector<std::string>& items) {
            std::string text = "{{";
            for (std::size_t i = 0; i < items.size(); ++i) text += (i ? ", " : "") + items[i];
            return text + "}}";
        };
        context.set("coil_of_pole", braced_list(coil_of_pole));
        context.set("pole_sign", braced_list(pole_sign));
        context.set("coil_failed", braced_list(coil_failed));
    }
    context.set("V_nominal", braced_matrix(nominal.V, ""));
    context.set("X_nominal", braced_matrices(nominal.X, ""));
    {
        std::string s = "{{\n";
        for (std::size_t j = 0; j < p; ++j)
            s += "    " + braced_matrices(nominal.dX[j], "    ") + (j + 1 < p ? ",\n" : "\n");
        context.set("dX_nominal", s + "}}");
    }

    const model::StagedModel staged = model::stage(model);
    std::vector<Output> gaps, pole_currents, flux, force, current_jacobian, position_jacobian, matrices;
    for (std::size_t j = 0; j < n; ++j) {
        gaps.push_back({index1(j), model.gaps[j]});
        pole_currents.push_back({index1(j), model.pole_currents[j]});
        flux.push_back({index1(j), staged.flux[j]});
    }
    // force_and_jacobians(): the three together, sharing what they have in common.
    std::vector<Output> together;
    for (std::size_t k = 0; k < p; ++k) {
        force.push_back({index1(k), staged.force[k]});
        together.push_back({"result.force[" + std::to_string(k) + "]", staged.force[k]});
    }
    for (std::size_t k = 0; k < p; ++k)
        for (std::size_t c = 0; c < m; ++c) {
            current_jacobian.push_back({index2(k, c), staged.current_jacobian[k][c]});
            together.push_back({fmt::format("result.current_jacobian[{}][{}]", k, c), staged.current_jacobian[k][c]});
        }
    for (std::size_t k = 0; k < p; ++k)
        for (std::size_t l = 0; l < p; ++l) {
            position_jacobian.push_back({index2(k, l), staged.position_jacobian[k][l]});
            together.push_back(
                {fmt::format("result.position_jacobian[{}][{}]", k, l), staged.position_jacobian[k][l]});
        }
    for (std::size_t k = 0; k < p; ++k)
        for (std::size_t r = 0; r < m; ++r)
            for (std::size_t c = 0; c < m; ++c) matrices.push_back({index3(k, r, c), staged.force_matrices[k][r][c]});

    context.set("gaps_body", body(model, staged, gaps, false, true));
    context.set("pole_currents_body", body(model, staged, pole_currents, true, false));
    context.set("flux_body", body(model, staged, flux, true, true));
    context.set("energy_body", body(model, staged, {{"result", staged.energy}}, true, true));
    context.set("force_body", body(model, staged, force, true, true));
    context.set("force_current_jacobian_body", body(model, staged, current_jacobian, true, true));
    context.set("force_position_jacobian_body", body(model, staged, position_jacobian, true, true));
    context.set("force_matrices_body", body(model, staged, matrices, false, true));
    context.set("force_and_jacobians_body", body(model, staged, together, true, true));

    return {a.name + "/" + a.name + ".hpp", render_template("header.hpp.mustache", context)};
}

}  // namespace ambc::emit
