#include "emit/report/power_optimal_json.hpp"

#include <cmath>
#include <limits>

#include "emit/report/json_values.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

namespace ambc::emit {

namespace {

using json = nlohmann::ordered_json;

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

json power_optimal_json(const model::MagneticModel& model, const solve::PowerOptimalSolution& solution) {
    const auto& spec = *model.actuator.power_optimal;
    json out;
    out["variables"] = "coil currents i [A], one per coil that carries current (the pole currents where every coil is one pole)";
    switch (spec.scheme) {
        case ir::BiasScheme::explicit_vector: out["bias_scheme"] = "explicit"; break;
        case ir::BiasScheme::nsns: out["bias_scheme"] = "NSNS"; break;
        case ir::BiasScheme::nnss: out["bias_scheme"] = "NNSS"; break;
        case ir::BiasScheme::linearization: out["bias_scheme"] = "linearization"; break;
    }
    out["bias"] = vector_values(solution.problem.bias);
    out["weights"] = spec.weights.empty() ? json("identity") : json("spec");
    out["force_max"] = solution.table.force_max;
    out["table"] = {{"layout", solution.table.dof_count == 2 ? "polar" : "line"},
                    {"angles", solution.table.angles},
                    {"magnitudes", solution.table.magnitudes},
                    {"values", solution.table.values.size()},
                    {"max_kkt_residual", solution.table.max_residual},
                    {"max_force_error", solution.table.max_force_error},
                    {"interpolation_samples", solution.table.interpolation_samples}};
    if (solution.paper)
        out["bias_linearization"] = {{"source", "power paper eq 28 (opposed horseshoes, flux half-way to saturation)"},
                                     {"current_scale_A", solution.paper->current_scale},
                                     {"force_scale_N", solution.paper->force_scale},
                                     {"frame_angle_deg", solution.paper->frame_angle * 180.0 / 3.14159265358979323846}};
    else
        out["bias_linearization"] = nullptr;

    json power = json::array();
    for (const auto& level : solution.power) {
        json row;
        row["force"] = level.force;
        row["cost_A2"] = {{"min", level.cost_min}, {"max", level.cost_max}};
        row["watts"] = level.watts_min ? json{{"min", *level.watts_min}, {"max", *level.watts_max}} : json(nullptr);
        if (solution.paper) {
            row["bias_linearization_cost_A2"] = {{"min", *level.linearization_cost_min}, {"max", *level.linearization_cost_max}};
            row["bias_linearization_watts"] = level.linearization_watts_min
                                                  ? json{{"min", *level.linearization_watts_min}, {"max", *level.linearization_watts_max}}
                                                  : json(nullptr);
        }
        power.push_back(row);
    }
    out["power"] = power;

    // The independent check (a direct minimisation, not the continuation).
    out["direct_minimisation_check"] = {{"nodes", solution.direct_check.nodes},
                                        {"max_relative_difference", solution.direct_check.max_relative_difference}};

    if (!solution.saturation.empty()) {
        json directions = json::array();
        double optimal_capacity = std::numeric_limits<double>::infinity();
        bool optimal_within = true;
        for (const auto& sat : solution.saturation) {
            directions.push_back({{"angle_deg", sat.angle * 180.0 / 3.14159265358979323846},
                                  {"power_optimal", optional_number(sat.power_optimal)},
                                  {"power_optimal_limit", sat.power_optimal ? json(sat.power_optimal_limit) : json(nullptr)},
                                  {"bias_linearization", optional_number(sat.bias_linearization)}});
            if (spec.flux_limited) {
                json& row = directions.back();
                row["flux_limited_capacity"] = optional_number(sat.flux_limited_capacity);
                row["flux_limited_active_at_capacity"] = sat.flux_limited_active;
                row["flux_limited_cost_A2_at_bias_linearization_reach"] =
                    optional_number(sat.flux_limited_cost_at_linearization_reach);
                row["bias_linearization_cost_A2_at_its_reach"] = optional_number(sat.linearization_cost_at_its_reach);
            }
            if (sat.power_optimal) optimal_capacity = std::min(optimal_capacity, *sat.power_optimal);
            else optimal_within = false;
        }
        std::optional<double> flux_limited_capacity;
        for (const auto& sat : solution.saturation)
            if (sat.flux_limited_capacity)
                flux_limited_capacity = std::min(flux_limited_capacity.value_or(*sat.flux_limited_capacity), *sat.flux_limited_capacity);
        out["saturation"] = {
            {"flux_limited_capacity", optional_number(flux_limited_capacity)},
            {"note", "force magnitude at which any pole, back-iron or journal flux first reaches B_sat, per table direction"},
            {"power_optimal_capacity", std::isfinite(optimal_capacity) ? json(optimal_capacity) : json(nullptr)},
            {"power_optimal_saturates_within_force_max", optimal_within},
            {"bias_linearization_capacity", optional_number(solution.linearization_capacity)},
            {"directions", directions}};
    } else {
        out["saturation"] = nullptr;
    }
    if (solution.flux_limited) {
        const auto& t = *solution.flux_limited;
        json corners = json::array();
        for (std::size_t c = 0; c < t.corner_angles.size(); ++c)
            corners.push_back({{"angle_deg", t.corner_angles[c] * 180.0 / 3.14159265358979323846}, {"active", t.corner_active[c]}});
        out["flux_limited_table"] = {
            {"note", "the emitted flux-limited inverse: the power-optimal map with every flux held within B_sat, "
                     "out to the capacity of each direction"},
            {"directions", t.capacity.size()},
            {"segments", t.segments.size()},
            {"magnitudes", t.magnitudes},
            {"capacity_min", t.min_capacity},
            {"capacity_max", t.max_capacity},
            {"capacity_corners", corners},
            {"max_residual", t.max_residual},
            {"max_force_error_fraction_of_capacity_max", t.max_force_error},
            {"max_flux_ratio_between_nodes", t.sample_flux_ratio},
            {"interpolation_samples", t.interpolation_samples}};
    }
    return out;
}

}  // namespace ambc::emit
