// inverse: the power-optimal look-up table (power-optimal paper; docs/spec.md).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "frontend/reader_core.hpp"

namespace ambc::spec::detail {

void SpecReader::read_inverse(const Field& field) {
    const auto map = read_map(field);
    if (!map) return;
    ir::PowerOptimalInverse inverse;
    inverse.where = location(field);
    const Fields fields = read_fields(*map, "inverse", inverse_keys);
    require(fields, "kind", "inverse", inverse.where);
    require(fields, "bias", "inverse", inverse.where);
    require(fields, "force_max", "inverse", inverse.where);
    bool ok = true;
    if (const Field* f = fields.find("kind")) {
        if (const auto kind = read_string(*f); kind && *kind != "power_optimal") {
            error(location(*f), "expected 'power_optimal' for 'kind', got '" + *kind + "'");
            ok = false;
        }
    } else {
        ok = false;
    }
    if (const Field* f = fields.find("bias")) {
        inverse.bias_where = location(*f);
        ok = read_bias(*f, inverse) && ok;
    } else {
        ok = false;
    }
    if (const Field* f = fields.find("force_max")) {
        if (const auto value = read_constant(*f)) {
            inverse.force_max = *value;
            check_positive(*value, location(*f), "inverse", "force_max", "N");
        } else {
            ok = false;
        }
    } else {
        ok = false;
    }
    if (const Field* f = fields.find("weights")) ok = read_weights(*f, inverse) && ok;
    if (const Field* f = fields.find("angles")) {
        if (const auto n = read_integer(*f, 4, 3600)) inverse.angles = static_cast<int>(*n);
        else ok = false;
    }
    if (const Field* f = fields.find("magnitudes")) {
        if (const auto n = read_integer(*f, 2, 10000)) inverse.magnitudes = static_cast<int>(*n);
        else ok = false;
    }
    if (const Field* f = fields.find("flux_limited")) {
        if (const auto text = read_string(*f)) {
            if (*text == "true") inverse.flux_limited = true;
            else if (*text == "false") inverse.flux_limited = false;
            else {
                error(location(*f), "expected true or false for 'flux_limited', got '" + *text + "'");
                ok = false;
            }
        }
    }
    for (const char* key : {"flux_limited_angles", "flux_limited_magnitudes"}) {
        const Field* f = fields.find(key);
        if (!f) continue;
        const bool angles = std::string_view(key) == "flux_limited_angles";
        if (const auto n = angles ? read_integer(*f, 12, 3600) : read_integer(*f, 4, 10000)) {
            if (angles) inverse.flux_limited_angles = static_cast<int>(*n);
            else inverse.flux_limited_magnitudes = static_cast<int>(*n);
        } else {
            ok = false;
        }
        if (!inverse.flux_limited) {
            error(location(*f), fmt::format("'{}' needs 'flux_limited: true'", key));
            ok = false;
        }
    }
    if (inverse.flux_limited && !actuator_.iron.saturation) {
        error(location(*fields.find("flux_limited")), "'flux_limited' needs iron: saturation (B_sat)");
        ok = false;
    }
    if (ok) ok = table_fits(inverse, fields);
    if (ok) actuator_.power_optimal = std::move(inverse);
}

// The tables a power-optimal inverse asks for, bounded before anything is
// solved: every node costs a KKT solve and about 5 kB while the table is
// built, and its values are written out twice (base-header and coil
// currents) as about 24 characters each. 3600 angles x 10000 magnitudes,
// inside each key's own range, would take 36 million nodes (std::bad_alloc);
// 3600 x 100 took 2 GB and wrote a 576 MB header. Docs: docs/spec.md, inverse.
bool SpecReader::table_fits(const ir::PowerOptimalInverse& inverse, const Fields& fields) {
    const std::size_t dofs = actuator_.dofs.size();
    if (dofs == 0 || dofs > 2) return true;  // no layout for more (solve/ says so)
    const std::size_t sets = std::max<std::size_t>(1, actuator_.coils.sets.empty() ? actuator_.poles.size()
                                                                                    : actuator_.coils.sets.size());
    const std::size_t lanes = sets + (sets & 1);  // ambc::padded_lane_count: an upper bound for both tables
    const auto angles = static_cast<std::size_t>(inverse.angles), magnitudes = static_cast<std::size_t>(inverse.magnitudes);
    const std::size_t nodes = dofs == 2 ? angles * magnitudes : 2 * magnitudes - 1;
    const std::size_t vectors = dofs == 2 ? 4 : 2;  // value and scaled derivatives per node (power_optimal_table.hpp)
    std::size_t values = nodes * vectors * 2 * lanes;
    std::size_t flux_nodes = 0;
    if (inverse.flux_limited) {
        const auto flux_magnitudes = static_cast<std::size_t>(inverse.flux_limited_magnitudes.value_or(dofs == 1 ? 64 : 24));
        flux_nodes = dofs == 2 ? static_cast<std::size_t>(inverse.flux_limited_angles) * flux_magnitudes : 2 * flux_magnitudes;
        values += flux_nodes * 2 * lanes;
    }
    const auto where_of = [&](std::initializer_list<const char*> keys) {
        for (const char* key : keys)
            if (const Field* f = fields.find(key)) return location(*f);
        return inverse.where;
    };
    if (nodes > ir::max_table_nodes) {
        error(where_of({"magnitudes", "angles"}),
              fmt::format("the power-optimal table would have {} nodes ({}), more than the {} ambc tabulates: lower "
                          "'angles' or 'magnitudes'",
                          nodes, dofs == 2 ? fmt::format("{} angles x {} magnitudes", angles, magnitudes)
                                           : fmt::format("2 x {} magnitudes - 1", magnitudes),
                          ir::max_table_nodes));
        return false;
    }
    if (flux_nodes > ir::max_table_nodes) {
        error(where_of({"flux_limited_magnitudes", "flux_limited_angles", "flux_limited"}),
              fmt::format("the flux-limited table would start from {} nodes, more than the {} ambc tabulates: lower "
                          "'flux_limited_angles' or 'flux_limited_magnitudes'",
                          flux_nodes, ir::max_table_nodes));
        return false;
    }
    const double bytes = static_cast<double>(values) * ir::table_bytes_per_value;
    if (bytes > static_cast<double>(ir::max_table_header_bytes)) {
        error(where_of({"magnitudes", "angles", "flux_limited_magnitudes", "flux_limited_angles"}),
              fmt::format("the power-optimal header would hold {} table values (about {:.3g} MB), more than the {} MB a "
                          "header may have: lower 'angles' or 'magnitudes'{}",
                          values, bytes / 1e6, ir::max_table_header_bytes / 1000000,
                          inverse.flux_limited ? " (or the flux-limited table's)" : ""));
        return false;
    }
    return true;
}

bool SpecReader::read_bias(const Field& field, ir::PowerOptimalInverse& inverse) {
    if (field.value.IsSequence()) {
        inverse.scheme = ir::BiasScheme::explicit_vector;
        for (const auto& entry : field.value) {
            if (!entry.IsScalar()) {
                error(location(entry), "expected a current for 'bias', got " + kind_of(entry));
                return false;
            }
            const auto value = evaluate(expression_text_of(entry), constant_scope_, "bias current");
            if (!value) return false;
            if (!real_value(*value)) {
                error(location(entry), "bias current is not a real number");
                return false;
            }
            inverse.bias.push_back(*value);
        }
        return true;
    }
    const auto map = read_map(field);
    if (!map) return false;
    const Fields fields = read_fields(*map, "bias", bias_keys);
    require(fields, "scheme", "bias", location(field));
    const Field* scheme = fields.find("scheme");
    if (scheme == nullptr) return false;
    const auto name = read_string(*scheme);
    if (!name) return false;
    if (*name == "NSNS") inverse.scheme = ir::BiasScheme::nsns;
    else if (*name == "NNSS") inverse.scheme = ir::BiasScheme::nnss;
    else if (*name == "linearization") {
        inverse.scheme = ir::BiasScheme::linearization;
        // Iron is read before the inverse; the linearization exists exactly when B_sat does.
        if (!actuator_.iron.saturation) {
            error(location(*scheme),
                  "bias scheme 'linearization' takes the bias column of the bias linearization, which needs "
                  "iron: saturation (B_sat)");
            return false;
        }
    } else {
        error(location(*scheme), "expected 'NSNS', 'NNSS' or 'linearization' for 'scheme', got '" + *name + "'");
        return false;
    }
    require(fields, "magnitude", "bias", location(field));
    const Field* magnitude = fields.find("magnitude");
    if (magnitude == nullptr) return false;
    const auto value = read_constant(*magnitude);
    if (!value) return false;
    check_positive(*value, location(*magnitude), "bias", "magnitude", "A");
    inverse.bias_magnitude = *value;
    return true;
}

bool SpecReader::read_weights(const Field& field, ir::PowerOptimalInverse& inverse) {
    const auto rows = read_list(field);
    if (!rows) return false;
    for (const auto& row : *rows) {
        if (!row.IsSequence()) {
            error(location(row), "expected a list (one row of Q) in 'weights', got " + kind_of(row));
            return false;
        }
        std::vector<ex> values;
        for (const auto& entry : row) {
            if (!entry.IsScalar()) {
                error(location(entry), "expected a number in 'weights', got " + kind_of(entry));
                return false;
            }
            const auto value = evaluate(expression_text_of(entry), constant_scope_, "entry of 'weights'");
            if (!value) return false;
            values.push_back(*value);
        }
        inverse.weights.push_back(std::move(values));
    }
    return true;
}

}  // namespace ambc::spec::detail
