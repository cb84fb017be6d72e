#include "emit/targets/bias_emitter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "ambc_version.hpp"
#include "emit/codegen/cxx_codegen.hpp"
#include "emit/codegen/cxx_literals.hpp"
#include "emit/codegen/template_renderer.hpp"
#include "emit/codegen/text_escape.hpp"
#include "model/linearization_equations.hpp"
#include "solve/bias/bias_bank.hpp"

namespace ambc::emit {

namespace {

using kainjow::mustache::data;

// Largest coil count for which the mask -> case table (2^coils entries) is emitted;
// above it, a binary search over the sorted masks.
constexpr std::size_t max_table_coils = 10;

}  // namespace

GeneratedFile emit_bias_header(const model::MagneticModel& model, const solve::NominalModel& nominal,
                               const solve::LinearizationResult& result) {
    const auto& a = model.actuator;
    const std::size_t sets = a.coils.sets.size(), p = model.dof_count;
    TemplateContext context;
    context.set("name", a.name);
    context.set("version", std::string(ambc::version));
    context.set("spec", text::shown_file_name(a.spec_basename));
    context.set("eq27_tolerance", scalar_literal(solve::eq27_tolerance));  // the firmware Newton's default
    // One bit per coil and one more for fault_mask::unknown_coil, so that no shift reaches the width.
    context.set("mask_type", sets < 8 ? "std::uint8_t" : sets < 16 ? "std::uint16_t" : sets < 32 ? "std::uint32_t" : "std::uint64_t");

    data coil_lines{data::type::list};
    for (std::size_t s = 0; s < sets; ++s) {
        std::string line = fmt::format("coil {} (bit {}): pole", s + 1, s);
        for (const auto& m : a.coils.sets[s].members)
            line += fmt::format(" {}{}", m.sign < 0 ? "-" : "+", a.poles[static_cast<std::size_t>(m.pole)].number);
        const auto& alive = model.coils.alive_sets;
        if (std::find(alive.begin(), alive.end(), static_cast<int>(s)) == alive.end()) line += "  (failed in the spec)";
        data d;
        d.set("line", line);
        coil_lines.push_back(d);
    }
    context.set("coil_lines", coil_lines);

    // Feasible cases only, base first; each as its coil currents' bias part
    // c0·W_0 and gains W_k/c0 (eq 28 with the set currents the amplifiers drive).
    // One entry per case for the header comment, the bank and its flux
    // bank (the templates lay them out; numbers come formatted from cxx_literals).
    std::vector<data> entries;
    std::vector<std::pair<std::uint64_t, std::size_t>> masks;
    std::size_t count = 0;
    // Each case's numbers come from solve/bias/bias_bank; here they are laid out.
    const Eigen::MatrixXd& S = result.flux_map.S;
    const auto rows = [](const std::vector<std::vector<double>>& matrix) {
        data list{data::type::list};
        for (std::size_t r = 0; r < matrix.size(); ++r) {
            data row;
            row.set("row", braced_row(matrix[r]));
            row.set("last", data(r + 1 == matrix.size()));
            list.push_back(row);
        }
        return list;
    };
    for (const auto& c : result.cases) {
        if (!c.feasible) continue;
        const solve::BiasBankEntry entry = solve::bias_bank_entry(a, nominal, S, c);
        std::string failed_text;
        for (int set : c.failed_sets) {
            failed_text += fmt::format("{}coil {} (pole", failed_text.empty() ? "" : ", ", set + 1);
            for (const auto& m : a.coils.sets[static_cast<std::size_t>(set)].members)
                failed_text += fmt::format(" {}", a.poles[static_cast<std::size_t>(m.pole)].number);
            failed_text += ")";
        }
        data d;
        d.set("index", std::to_string(count));
        d.set("failed", failed_text.empty() ? std::string("none") : failed_text);
        d.set("mask", std::to_string(entry.failed_mask));
        d.set("c0", scalar_literal(c.bias));
        d.set("capacity", scalar_literal(*c.load_capacity));
        d.set("bias", braced_row(entry.coil_bias));
        d.set("gain", rows(entry.coil_gain));
        d.set("flux_bias", braced_row(entry.flux_bias));
        d.set("flux_gain", rows(entry.flux_gain));
        entries.push_back(d);
        masks.push_back({entry.failed_mask, count});
        ++count;
    }
    data cases{data::type::list};
    for (std::size_t i = 0; i < entries.size(); ++i) {
        entries[i].set("last", data(i + 1 == entries.size()));
        cases.push_back(entries[i]);
    }
    context.set("no_cases", data(count == 0));
    context.set("element_count", std::to_string(S.rows()));
    context.set("saturation", scalar_literal(*result.saturation));
    std::string labels;
    for (std::size_t e = 0; e < result.flux_map.labels.size(); ++e)
        labels += (e == 0 ? "" : e % 8 == 0 ? ",\n//   " : ", ") + result.flux_map.labels[e];
    context.set("element_labels", labels);
    context.set("cases", cases);
    const auto& base = result.cases.front();
    context.set("base_linearized", base.feasible ? "true" : "false");
    context.set("infeasible", data(!base.feasible));
    context.set("reason", base.feasible ? std::string() : base.reason);
    context.set("case_count", std::to_string(count));

    std::sort(masks.begin(), masks.end());
    const bool table = sets <= max_table_coils;
    context.set("use_table", table);
    context.set("use_search", !table);
    if (table) {
        std::vector<int> lookup(std::size_t{1} << sets, -1);
        for (const auto& [mask, index] : masks) lookup[mask] = static_cast<int>(index);
        std::string s = "{{";
        for (std::size_t i = 0; i < lookup.size(); ++i)
            s += (i ? (i % 16 == 0 ? ",\n    " : ", ") : "") + std::to_string(lookup[i]);
        context.set("case_table", s + "}}");
        context.set("table_size", std::to_string(lookup.size()));
        context.set("sorted_masks", std::string());
        context.set("sorted_cases", std::string());
    } else {
        context.set("case_table", std::string());
        context.set("table_size", std::string());
        std::string keys = "{{", values = "{{";
        for (std::size_t i = 0; i < masks.size(); ++i) {
            keys += (i ? ", " : "") + std::to_string(masks[i].first) + "u";
            values += (i ? ", " : "") + std::to_string(masks[i].second);
        }
        context.set("sorted_masks", keys + "}}");
        context.set("sorted_cases", values + "}}");
    }
    // X_j in coil currents, every coil alive: T' (-V'D_jV) T with T the sets' sign pattern.
    const std::vector<Eigen::MatrixXd> X_coil = nominal.force_matrices(model::set_to_pole(a));
    std::string xs = "{{\n";
    for (std::size_t j = 0; j < p; ++j) {
        const Eigen::MatrixXd& X = X_coil[j];
        xs += "    {{\n";
        for (Eigen::Index r = 0; r < X.rows(); ++r) {
            std::vector<double> row(static_cast<std::size_t>(X.cols()));
            for (Eigen::Index c2 = 0; c2 < X.cols(); ++c2) row[static_cast<std::size_t>(c2)] = X(r, c2);
            xs += "        " + braced_row(row) + (r + 1 < X.rows() ? ",\n" : "\n");
        }
        xs += std::string("    }}") + (j + 1 < p ? ",\n" : "\n");
    }
    context.set("X_coil", xs + "}}");

    // Ψ and its Jacobian as derived by the model (eq 69), in straight-line
    // code over the X_coil table; entries of X_coil that are exactly zero (poles
    // of different circuits) are substituted first, so their terms vanish.
    const auto equations = model::derive_linearization_equations(sets, p);
    GiNaC::exmap zeros;
    std::map<std::string, std::string> names;
    CodegenOptions options;  // sums in index order: W by coil then column, X_coil by dof, row, column
    for (std::size_t r = 0; r < sets; ++r)
        for (std::size_t c2 = 0; c2 <= p; ++c2) {
            names[equations.w(r, c2).get_name()] = fmt::format("W[{}][{}]", r, c2);
            options.symbol_order.push_back(equations.w(r, c2).get_name());
        }
    for (std::size_t j = 0; j < p; ++j)
        for (std::size_t s = 0; s < sets; ++s)
            for (std::size_t t = s; t < sets; ++t) {
                const auto& symbol = equations.x(j, s, t);
                names[symbol.get_name()] = fmt::format("X_coil<T>[{}][{}][{}]", j, s, t);
                options.symbol_order.push_back(symbol.get_name());
                const auto si = static_cast<Eigen::Index>(s), ti = static_cast<Eigen::Index>(t);
                if (X_coil[j](si, ti) == 0 && X_coil[j](ti, si) == 0) zeros[symbol] = 0;
            }
    std::vector<Output> residual, jacobian;
    for (std::size_t k = 0; k < equations.residual.size(); ++k) {
        const GiNaC::ex value = equations.residual[k].subs(zeros);
        if (!value.is_zero()) residual.push_back({fmt::format("r[{}]", k), value});
        for (std::size_t u = 0; u < equations.unknowns.size(); ++u) {
            const GiNaC::ex d = equations.jacobian[k][u].subs(zeros);
            if (!d.is_zero()) jacobian.push_back({fmt::format("J[{}][{}]", k, u), d});
        }
    }
    auto trimmed = [](std::string text) {
        if (!text.empty() && text.back() == '\n') text.pop_back();  // the template supplies the line break
        return text;
    };
    context.set("residual_body", trimmed(emit_straight_line(residual, names, options)));
    context.set("jacobian_body", trimmed(emit_straight_line(jacobian, names, options)));
    return {a.name + "/" + a.name + "_bias.hpp", render_template("bias.hpp.mustache", context)};
}

}  // namespace ambc::emit
