#include "emit/codegen/circuit_terms_text.hpp"

#include <fmt/format.h>

#include "solve/nominal.hpp"

namespace ambc::emit {

namespace {

// "0.05 m" when every pole has the same value, else "per pole 0.05 0.06 ... m".
std::string per_pole_text(const std::vector<GiNaC::ex>& values, const std::string& unit) {
    std::vector<double> v;
    for (const auto& e : values) v.push_back(solve::to_double(e));
    bool same = true;
    for (double x : v) same = same && x == v.front();
    if (same) return fmt::format("{:g} {}", v.front(), unit);
    std::string s = "per pole";
    for (double x : v) s += fmt::format(" {:g}", x);
    return s + " " + unit;
}

}  // namespace

std::vector<std::string> circuit_terms_lines(const ir::Actuator& a) {
    if (!a.iron.permeability && !a.fringing && !a.leakage)
        return {"Iron reluctance, leakage and fringing are neglected, as in the paper."};
    std::vector<std::string> lines{"Beyond the paper's ideal circuit (ambc model/pole_path.hpp):"};
    if (a.iron.permeability)
        lines.push_back(fmt::format("  iron of mu_r {:g} in series with each gap: {} long, {}",
                                    solve::to_double(*a.iron.permeability), per_pole_text(a.iron.path_lengths, "m"),
                                    per_pole_text(a.iron.path_areas, "m^2")));
    else
        lines.push_back("  ideal iron (no iron.permeability)");
    if (a.fringing)
        lines.push_back(fmt::format("  fringing: {:g} times the edge permeance (2e/pi) ln(1 + pi r/(2g)) of each face "
                                    "(width {}, length {}, reach r {})",
                                    solve::to_double(a.fringing->factor), per_pole_text(a.fringing->widths, "m"),
                                    per_pole_text(a.fringing->lengths, "m"), per_pole_text(a.fringing->reaches, "m")));
    else
        lines.push_back("  no fringing");
    if (a.leakage)
        lines.push_back(fmt::format("  slot leakage {:g} H between neighbouring poles: in the coils' flux "
                                    "(inductance), never in a gap's (force)",
                                    solve::to_double(a.leakage->permeance)));
    else
        lines.push_back("  no slot leakage");
    return lines;
}

}  // namespace ambc::emit
