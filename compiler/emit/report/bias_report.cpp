#include "emit/report/bias_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "emit/report/json_values.hpp"

namespace ambc::emit {

namespace {

using json = nlohmann::ordered_json;

json pole_numbers(const model::MagneticModel& model, const std::vector<int>& poles) {
    json out = json::array();
    for (int p : poles) out.push_back(model.actuator.poles[static_cast<std::size_t>(p)].number);
    return out;
}

}  // namespace

json linearization_report(const model::MagneticModel& model, const solve::LinearizationResult& result) {
    const auto& a = model.actuator;
    json out;
    out["saturation"] = result.saturation ? json(*result.saturation) : json(nullptr);
    json dofs = json::array();
    for (int k : result.capacity_dofs) dofs.push_back(a.dofs[static_cast<std::size_t>(k)].name);
    out["capacity_dofs"] = dofs;
    out["bias_rule"] = a.linearization->bias ? "given in the spec"
                                             : "auto: c0 = sqrt(load_capacity), W balanced so that the best zeta of eq 46 is 1";
    out["starts"] = a.linearization->starts;
    out["seed"] = a.linearization->seed;
    out["faults"] = result.all_faults ? "all" : "listed";
    out["symmetry_order"] = result.symmetry_order;
    out["solved_classes"] = result.solved_classes;
    out["elements"] = result.flux_map.labels;
    out["pole_flux_bound"] = result.pole_flux_bound ? json(*result.pole_flux_bound) : json(nullptr);
    json cases = json::array();
    for (const auto& c : result.cases) {
        json e;
        e["failed"] = pole_numbers(model, c.failed_poles);
        json failed_coils = json::array();
        for (int set : c.failed_sets) failed_coils.push_back(set + 1);
        e["failed_coils"] = failed_coils;
        e["alive"] = pole_numbers(model, c.alive_poles);
        e["feasible"] = c.feasible;
        if (!c.feasible) {
            e["reason"] = c.reason;
            e["K"] = matrix_rows(c.K);
            cases.push_back(e);
            continue;
        }
        e["origin"] = c.origin;
        e["solutions_found"] = c.solutions_found;
        e["W"] = matrix_rows(c.W);
        e["K"] = matrix_rows(c.K);
        e["bias"] = c.bias;
        e["load_capacity"] = c.load_capacity ? json(*c.load_capacity) : json(nullptr);
        e["multistart_load_capacity"] = c.multistart_capacity ? json(*c.multistart_capacity) : json(nullptr);
        e["load_capacity_back_iron_unlimited"] =
            c.capacity_back_iron_unlimited ? json(*c.capacity_back_iron_unlimited) : json(nullptr);
        json limiting;
        limiting["element"] = result.flux_map.labels[c.limiting];
        json dir = json::array();
        for (Eigen::Index k = 0; k < c.limiting_direction.size(); ++k) dir.push_back(c.limiting_direction(k));
        limiting["direction"] = dir;
        if (c.limiting_direction.size() == 2)
            limiting["angle_deg"] =
                std::atan2(c.limiting_direction(1), c.limiting_direction(0)) * 180.0 / 3.14159265358979323846;
        e["limiting"] = limiting;
        e["residual"] = c.residual;
        const auto& cert = c.certificate;
        json certificate;
        certificate["kkt_residual"] = cert.kkt_residual;
        certificate["kkt_tolerance"] = solve::kkt_tolerance;
        certificate["first_order_optimal"] = cert.first_order_optimal;
        certificate["active"] = cert.active;
        certificate["distinct_starts"] = cert.distinct_starts;
        certificate["polished"] = cert.polished;
        certificate["distinct_maxima"] = cert.distinct_maxima;
        certificate["reaching_best"] = cert.reaching_best;
        certificate["upper_bound"] = cert.upper_bound ? json(*cert.upper_bound) : json(nullptr);
        certificate["gap"] = cert.gap ? json(*cert.gap) : json(nullptr);
        e["certificate"] = certificate;
        json axis = json::object();
        for (std::size_t k = 0; k < c.axis_capacity.size(); ++k) axis[a.dofs[k].name] = c.axis_capacity[k];
        e["axis_capacity"] = axis;
        json polar = json::array();
        for (const auto& point : c.polar) polar.push_back({point.angle_deg, point.capacity});
        e["polar"] = polar;
        cases.push_back(e);
    }
    out["cases"] = cases;
    return out;
}

std::string linearization_text(const model::MagneticModel& model, const solve::LinearizationResult& result) {
    const auto& a = model.actuator;
    std::string s = "\nBias linearization (eq 27-28), load capacity (eq 44-47)";
    if (result.saturation) s += fmt::format(" at B_sat = {:g} T", *result.saturation);
    s += ":\n";
    if (result.pole_flux_bound)
        s += fmt::format("  no linearization of this stator can exceed {:.6g} N (pole-flux bound)\n", *result.pole_flux_bound);
    for (const auto& c : result.cases) {
        std::string failed;
        for (int p : c.failed_poles) failed += (failed.empty() ? "" : ", ") + std::to_string(a.poles[static_cast<std::size_t>(p)].number);
        s += fmt::format("  failed: {}\n", failed.empty() ? "none" : failed);
        if (!c.feasible) {
            s += "    not linearizable: " + c.reason + "\n";
            continue;
        }
        const auto& cert = c.certificate;
        s += fmt::format("    c0 {:.6g} sqrt(N), load capacity {:.6g} N, limited by {}\n", c.bias,
                         c.load_capacity.value_or(0.0), result.flux_map.labels[c.limiting]);
        s += fmt::format("    certificate: KKT residual {:.2g} ({}), {} of {} polished starts reached it, {} distinct maxima",
                         cert.kkt_residual, cert.first_order_optimal ? "first-order optimal" : "NOT first-order optimal",
                         cert.reaching_best, cert.polished, cert.distinct_maxima);
        if (cert.gap && *cert.gap < 1e-9)
            s += ", at the bound: globally optimal";
        else if (cert.gap)
            s += fmt::format(", {:.3g} % below the bound", 100 * *cert.gap);
        s += "\n";
    }
    return s;
}

}  // namespace ambc::emit
