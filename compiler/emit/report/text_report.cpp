#include "emit/report/text_report.hpp"

#include <fmt/format.h>

#include "emit/codegen/circuit_terms_text.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "emit/codegen/canonical_printer.hpp"

namespace ambc::emit {

namespace {

std::string matrix_text(const Eigen::MatrixXd& m, const std::string& indent) {
    std::string s;
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        s += indent;
        for (Eigen::Index c = 0; c < m.cols(); ++c) s += fmt::format("{:>13.6g}", m(r, c));
        s += "\n";
    }
    return s;
}

}  // namespace

std::string text_report(const model::MagneticModel& model, const solve::NominalModel& nominal) {
    const auto& a = model.actuator;
    std::string s = fmt::format("{}: {}\n", a.name, a.title);
    s += fmt::format("  {} poles, {} coils, {} independent currents, {} dofs\n", model.pole_count, a.coils.sets.size(),
                     model.current_count, model.dof_count);
    s += "\nPoles (gap as a function of the position):\n";
    for (std::size_t j = 0; j < a.poles.size(); ++j) {
        const auto& pole = a.poles[j];
        s += fmt::format("  {:>2}  area {:<10g} turns {:<6g} gap {}\n", pole.number, solve::to_double(pole.area),
                         solve::to_double(pole.turns), canonical_text(pole.gap));
    }
    if (a.iron.permeability || a.fringing || a.leakage) {
        s += "\n";
        for (const auto& line : circuit_terms_lines(a)) s += line + "\n";
    }
    s += "\nCoils (poles wound in series on one amplifier; - in reverse):\n";
    for (std::size_t c = 0; c < a.coils.sets.size(); ++c) {
        s += fmt::format("  {:>2}  poles", c + 1);
        for (const auto& member : a.coils.sets[c].members)
            s += fmt::format(" {}{}", member.sign < 0 ? "-" : "+", a.poles[static_cast<std::size_t>(member.pole)].number);
        if (std::find(model.coils.alive_sets.begin(), model.coils.alive_sets.end(), static_cast<int>(c)) ==
            model.coils.alive_sets.end())
            s += "  (failed)";
        s += "\n";
    }
    s += fmt::format("\nK (pole currents from independent currents, eq 15): {}\n", model.coils.description);
    s += matrix_text(nominal.K, "  ");
    s += "\nV at nominal (B = V I, eq 9) [T/A]:\n" + matrix_text(nominal.V, "  ");
    for (std::size_t k = 0; k < a.dofs.size(); ++k)
        s += fmt::format("\nX_{} at nominal (F = î' X î, eq 16) [N/A^2]:\n", a.dofs[k].name) +
             matrix_text(nominal.X[k], "  ");
    return s;
}

namespace {

constexpr double degrees_per_radian = 57.295779513082320876798;

// "towards 22.5 deg" for two dofs, "for +x" / "for -x" for one.
std::string direction_text(const model::MagneticModel& model, double angle) {
    if (model.dof_count == 1)
        return fmt::format("for {}{}", std::cos(angle) >= 0 ? "+" : "-", model.actuator.dofs.front().name);
    return fmt::format("towards {:.4g} deg", std::round(angle * degrees_per_radian * 1e4) / 1e4 + 0.0);
}

// The direction whose power-optimal currents reach B_sat at the smallest force, if any does within force_max.
const solve::DirectionalSaturation* first_saturating(const solve::PowerOptimalSolution& solution, std::size_t& count) {
    const solve::DirectionalSaturation* first = nullptr;
    count = 0;
    for (const auto& sat : solution.saturation) {
        if (!sat.power_optimal) continue;
        ++count;
        if (!first || *sat.power_optimal < *first->power_optimal) first = &sat;
    }
    return first;
}

std::string vector_text(const Eigen::VectorXd& v) {
    std::string s = "{";
    for (Eigen::Index k = 0; k < v.size(); ++k) s += fmt::format("{}{:.6g}", k ? ", " : "", v(k));
    return s + "}";
}

}  // namespace

std::string power_optimal_text(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution) {
    const auto& spec = *model.actuator.power_optimal;
    const auto& t = solution.table;
    std::string s = "\nPower-optimal inverse (power paper, section 3: least (i - i_o)'Q(i - i_o) for each force):\n";
    const char* scheme = spec.scheme == ir::BiasScheme::nsns            ? "NSNS"
                         : spec.scheme == ir::BiasScheme::nnss          ? "NNSS"
                         : spec.scheme == ir::BiasScheme::linearization ? "the bias linearization's"
                                                                        : "as given";
    s += fmt::format("  bias i_o ({}): {} A; weighting Q: {}\n", scheme, vector_text(solution.problem.bias),
                     spec.weights.empty() ? "identity" : "as given in the spec");
    if (t.dof_count == 2)
        s += fmt::format("  table: {} directions x {} magnitudes, 0 to {:g} N, bicubic Hermite\n", t.angles, t.magnitudes,
                         t.force_max);
    else
        s += fmt::format("  table: {} nodes from -{:g} to {:g} {}, cubic Hermite\n", 2 * t.magnitudes - 1, t.force_max,
                         t.force_max, model.actuator.dofs.front().kind == ir::DofKind::rotation ? "N*m" : "N");
    s += fmt::format("  accuracy: worst relative KKT residual at the nodes {:.2g}; the force of the interpolated currents "
                     "is within {:.3g} % of force_max at {} forces between the nodes (the compiler refuses above {:g} %)\n",
                     t.max_residual, 100 * t.max_force_error, t.interpolation_samples, 100 * solve::table_force_tolerance);
    s += fmt::format("  independent check (direct minimisation) at {} nodes: currents differ by at most {:.2g} (relative)\n",
                     solution.direct_check.nodes, solution.direct_check.max_relative_difference);
    if (!solution.power.empty()) {
        const auto& last = solution.power.back();
        s += fmt::format("  cost i'Qi at |f| = {:g} N: {:.4g} to {:.4g} A^2 over the directions", last.force, last.cost_min,
                         last.cost_max);
        if (last.watts_max) s += fmt::format(" ({:.4g} to {:.4g} W in the coils)", *last.watts_min, *last.watts_max);
        s += "\n";
    }
    if (solution.saturation.empty()) {
        s += "  saturation: not checked (the spec gives no iron: saturation)\n";
    } else {
        std::size_t count = 0;
        const auto* first = first_saturating(solution, count);
        if (first)
            s += fmt::format("  saturation: WARNING: in {} of {} table directions the currents reach B_sat inside force_max; "
                             "first {} at {:.4g} N ({}), below force_max {:g} N\n",
                             count, solution.saturation.size(), direction_text(model, first->angle), *first->power_optimal,
                             first->power_optimal_limit, t.force_max);
        else
            s += fmt::format("  saturation: no flux reaches B_sat within force_max ({:g} N) in any of the {} table directions\n",
                             t.force_max, solution.saturation.size());
        if (solution.linearization_capacity)
            s += fmt::format("  bias linearization (eq 28) for comparison: load capacity {:.4g} N\n", *solution.linearization_capacity);
    }
    if (solution.flux_limited) {
        const auto& f = *solution.flux_limited;
        s += fmt::format("  flux-limited table (every flux held within B_sat past saturation): {} directions in {} segments x "
                         "{} magnitudes, capacity {:.4g} to {:.4g} N; force within {:.3g} % of the largest capacity, "
                         "|B|/B_sat at most {:.4g} between the nodes\n",
                         f.capacity.size(), f.segments.size(), f.magnitudes, f.min_capacity, f.max_capacity,
                         100 * f.max_force_error, f.sample_flux_ratio);
    }
    return s;
}

std::vector<Diagnostic> power_optimal_warnings(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution) {
    std::size_t count = 0;
    const auto* first = first_saturating(solution, count);
    if (!first) return {};
    const auto& spec = *model.actuator.power_optimal;
    return {Diagnostic{
        spec.where,
        fmt::format("the power-optimal table's force range reaches saturation: {} the currents drive {} to B_sat at {:.4g} N, "
                    "below force_max ({:g} N), and so in {} of {} table directions; past it the table follows a "
                    "linear-iron model the actuator no longer obeys (its force is less than asked): lower force_max to at most "
                    "{:.4g} N{}",
                    direction_text(model, first->angle), first->power_optimal_limit, *first->power_optimal,
                    solution.table.force_max, count, solution.saturation.size(), *first->power_optimal,
                    spec.flux_limited ? ", or call power_optimal::flux_limited, which holds every flux within B_sat"
                                      : ", or add flux_limited: true for a table that holds every flux within B_sat"),
        true}};
}

}  // namespace ambc::emit
