#include "emit/text_report.hpp"

#include <fmt/format.h>

#include "emit/circuit_terms_text.hpp"

#include <algorithm>

#include "emit/canonical_printer.hpp"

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

}  // namespace ambc::emit
