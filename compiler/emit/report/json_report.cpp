#include "emit/report/json_report.hpp"

#include <algorithm>

#include "ambc_version.hpp"
#include "emit/report/bias_report.hpp"
#include "emit/codegen/canonical_printer.hpp"
#include "emit/targets/dynamics_emitter.hpp"
#include "emit/report/json_values.hpp"
#include "emit/report/power_optimal_json.hpp"
#include "emit/codegen/text_escape.hpp"

namespace ambc::emit {

namespace {

using json = nlohmann::ordered_json;

}  // namespace

json json_report(const model::MagneticModel& model, const solve::NominalModel& nominal,
                 const ReportInputs& inputs) {
    const auto& a = model.actuator;
    json report;
    report["name"] = a.name;
    report["title"] = a.title;
    // The full file name (the generated code shows it reduced to a safe
    // form), as UTF-8: JSON has no other text.
    report["spec"] = text::json_string(a.spec_basename);
    report["ambc_version"] = ambc::version;

    report["dofs"] = json::array();
    json dof_details = json::array();
    for (const auto& dof : a.dofs) {
        report["dofs"].push_back(dof.name);
        dof_details.push_back({{"name", dof.name},
                               {"kind", dof.kind == ir::DofKind::rotation ? "rotation" : "translation"},
                               {"nominal", solve::to_double(dof.nominal)}});
    }
    report["dof_details"] = dof_details;
    report["coils"] = a.coils.sets.size();
    report["independent_currents"] = model.current_count;

    json poles = json::array();
    for (std::size_t j = 0; j < a.poles.size(); ++j) {
        const auto& pole = a.poles[j];
        json p;
        p["number"] = pole.number;
        if (!pole.label.empty()) p["label"] = pole.label;
        if (pole.angle) p["angle"] = solve::to_double(*pole.angle);
        p["area"] = solve::to_double(pole.area);
        p["turns"] = solve::to_double(pole.turns);
        p["gap"] = canonical_text(pole.gap);
        p["nominal_gap"] = nominal.gaps(static_cast<Eigen::Index>(j));
        json gradient = json::array();  // ∂g/∂q per dof at nominal: which way the pole pulls (the report's drawing)
        for (std::size_t k = 0; k < a.dofs.size(); ++k) gradient.push_back(solve::to_double(model.gap_gradient[k][j].subs(model.nominal)));
        p["gap_gradient"] = gradient;
        poles.push_back(p);
    }
    report["poles"] = poles;

    json circuits = json::array();
    for (const auto& circuit : a.circuits) {
        json c = json::array();
        for (int pole : circuit.poles) c.push_back(pole + 1);
        circuits.push_back(c);
    }
    report["circuits"] = circuits;
    // Only when the spec goes beyond the ideal circuit (model/pole_path.hpp).
    const auto doubles = [](const std::vector<GiNaC::ex>& values) {
        json list = json::array();
        for (const auto& v : values) list.push_back(solve::to_double(v));
        return list;
    };
    if (a.iron.permeability || a.fringing || a.leakage) {
        json terms = json::object();
        if (a.iron.permeability)
            terms["iron"] = {{"permeability", solve::to_double(*a.iron.permeability)},
                             {"path_lengths", doubles(a.iron.path_lengths)},
                             {"path_areas", doubles(a.iron.path_areas)}};
        if (a.fringing)
            terms["fringing"] = {{"factor", solve::to_double(a.fringing->factor)},
                                 {"widths", doubles(a.fringing->widths)},
                                 {"lengths", doubles(a.fringing->lengths)},
                                 {"reaches", doubles(a.fringing->reaches)}};
        if (a.leakage) terms["leakage"] = {{"permeance", solve::to_double(a.leakage->permeance)}};
        report["circuit_terms"] = terms;
    }

    json sets = json::array();
    for (const auto& set : a.coils.sets) {
        json s = json::array();
        for (const auto& member : set.members) s.push_back(member.sign * (member.pole + 1));
        sets.push_back(s);
    }
    report["coil_sets"] = sets;
    json failed = json::array();
    for (int pole : a.coils.failed_poles) failed.push_back(pole + 1);
    report["failed"] = failed;
    json failed_coils = json::array();
    for (std::size_t s = 0; s < a.coils.sets.size(); ++s)
        if (std::find(model.coils.alive_sets.begin(), model.coils.alive_sets.end(), static_cast<int>(s)) ==
            model.coils.alive_sets.end())
            failed_coils.push_back(s + 1);
    report["failed_coils"] = failed_coils;
    report["K_basis"] = model.coils.description;

    report["V"] = matrix_rows(nominal.V);
    report["K"] = matrix_rows(nominal.K);
    json x = json::object();
    json dx = json::object();
    for (std::size_t j = 0; j < a.dofs.size(); ++j) {
        x[a.dofs[j].name] = matrix_rows(nominal.X[j]);
        json per = json::object();
        for (std::size_t k = 0; k < a.dofs.size(); ++k) per[a.dofs[k].name] = matrix_rows(nominal.dX[j][k]);
        dx[a.dofs[j].name] = per;
    }
    report["X"] = x;
    report["dX"] = dx;
    if (inputs.linearization) report["linearization"] = linearization_report(model, *inputs.linearization);
    if (inputs.electrical) add_dynamics_json(report, model, *inputs.electrical);
    if (inputs.power_optimal) report["power_optimal"] = power_optimal_json(model, *inputs.power_optimal);
    return report;
}

}  // namespace ambc::emit
