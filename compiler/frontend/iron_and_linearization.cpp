// iron (B_sat, back iron and journal paths of each circuit) and the bias
// linearization with its failure sets (bias paper §3-5, eq 33-47).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "frontend/reader_core.hpp"
#include "ir/constant_value.hpp"

namespace ambc::spec::detail {

// The linearization is solved whenever the spec gives B_sat (the bias and
// the load capacity are chosen against it), or asks for it explicitly.
void SpecReader::read_linearization(const Field* field, const Field* faults, const SourceLocation& root_where) {
    if (!field && !faults && !actuator_.iron.saturation) return;
    ir::Linearization lin;
    lin.where = field ? location(*field) : faults ? location(*faults) : root_where;
    if (field) {
        if (const auto map = read_map(*field)) {
            const Fields fields = read_fields(*map, "linearization", linearization_keys);
            if (const Field* f = fields.find("bias")) {
                if (f->value.IsScalar() && f->value.Scalar() == "auto") {
                    lin.bias.reset();
                } else if (const auto bias = read_constant(*f)) {
                    lin.bias = *bias;
                    check_positive(*bias, location(*f), "linearization", "bias", "sqrt(N)");
                }
            }
            if (const Field* f = fields.find("starts"))
                if (const auto v = read_integer(*f, 1, 100000)) lin.starts = static_cast<int>(*v);
            if (const Field* f = fields.find("seed"))
                if (const auto v = read_integer(*f, 0, 999999999999999999L)) lin.seed = static_cast<std::uint64_t>(*v);
        }
    }
    if (faults) {
        if (faults->value.IsScalar() && faults->value.Scalar() == "all") {
            lin.all_faults = true;
            if (actuator_.coils.sets.size() > 20)
                error(location(*faults), "'faults: all' for " + std::to_string(actuator_.coils.sets.size()) +
                                             " coils would be over a million cases; list the failure sets instead");
        } else if (faults->value.IsScalar() && !faults->value.IsNull()) {
            error(location(*faults), "expected 'all' or a list of failure sets for 'faults', got '" +
                                         faults->value.Scalar() + "'");
        } else if (const auto list = read_list(*faults)) {
            if (list->size() > max_listed_faults) {
                error(location(*faults), fmt::format("'faults' lists {} failure sets: at most {}", list->size(),
                                                     max_listed_faults));
                actuator_.linearization = std::move(lin);
                return;
            }
            for (const auto& entry : *list) {
                if (!entry.IsSequence() || entry.size() == 0) {
                    error(location(entry), "expected a non-empty list of pole numbers for each failure set");
                    continue;
                }
                if (!fits_pole_count(entry, location(entry), "a failure set")) continue;
                std::vector<int> poles;
                for (const auto& element : entry) {
                    const auto number = read_pole_number(element, "faults", "a failure set", false);
                    if (!number) continue;
                    if (std::find(poles.begin(), poles.end(), *number - 1) != poles.end()) {
                        error(location(element), "pole " + std::to_string(*number) + " is twice in one failure set");
                        continue;
                    }
                    poles.push_back(*number - 1);
                }
                std::sort(poles.begin(), poles.end());
                lin.faults.push_back(poles);
                lin.faults_where.push_back(location(entry));
            }
        }
    }
    if (!actuator_.iron.saturation)
        error(lin.where, "the bias linearization needs iron.saturation: its bias and load capacity are chosen against B_sat");
    actuator_.linearization = std::move(lin);
}

std::optional<IronPathSpec> SpecReader::read_iron_path_spec(const Field& field) {
    const auto map = read_map(field);
    if (!map) return std::nullopt;
    IronPathSpec spec;
    spec.which = field.key;
    spec.where = location(field);
    const Fields fields = read_fields(*map, field.key, iron_path_keys);
    require(fields, "area", field.key, spec.where);
    if (const Field* f = fields.find("area")) spec.area = *f;
    if (const Field* f = fields.find("length")) spec.length = *f;
    if (!spec.area) return std::nullopt;
    return spec;
}

void SpecReader::read_iron(const Field& field) {
    const auto map = read_map(field);
    if (!map) return;
    actuator_.iron.where = location(field);
    const Fields fields = read_fields(*map, "iron", iron_keys);
    if (const Field* f = fields.find("saturation")) {
        if (const auto saturation = read_constant(*f)) {
            actuator_.iron.saturation = *saturation;
            const auto before = diagnostics_.size();
            check_positive(*saturation, location(*f), "iron", "saturation", "T");
            if (diagnostics_.size() == before) check_saturation_scale(*saturation, location(*f));
        }
    }
    for (const char* which : {"back_iron", "journal"})
        if (const Field* f = fields.find(which))
            if (auto spec = read_iron_path_spec(*f)) iron_paths_.push_back(std::move(*spec));
    read_iron_permeability(fields);
}

// The bias linearization works with forces of order B_sat^2 A/(2 mu0) per
// pole and with their squares: a B_sat that puts them outside 1e+-100 N
// (1e308 T, 1e-300 T) would overflow or underflow double precision in
// the solve, so it is refused here, where check, report and compile all see it.
void SpecReader::check_saturation_scale(const ex& saturation, const SourceLocation& where) {
    const ex mu0 = builtin_constants().at("mu0");
    for (const auto& pole : actuator_.poles) {
        if (!real_value(pole.area)) continue;
        const ir::ConstantValue force = ir::evaluate_constant(saturation * saturation * pole.area / (2 * mu0));
        const bool finite = force.status == ir::ConstantStatus::real;
        const bool too_large = force.status == ir::ConstantStatus::too_large || (finite && force.value > 1e100);
        const bool too_small = force.status == ir::ConstantStatus::too_small || (finite && force.value < 1e-100);
        if (!too_large && !too_small) continue;
        error(where, fmt::format("iron saturation of {} T lets pole {} pull with {} N (B_sat^2 A/(2 mu0)): {} "
                                 "1e{}100 N the bias linearization {} double precision",
                                 ir::evaluate_constant(saturation).text, pole.number, force.text,
                                 too_large ? "above" : "below", too_large ? "+" : "-",
                                 too_large ? "overflows" : "underflows"));
        return;
    }
}

// One value per segment: a single expression is shared by all of them.
std::optional<std::vector<ex>> SpecReader::read_segment_values(const Field& field, const std::string& which,
                                                               std::size_t segments, bool lists_allowed,
                                                               const std::string& unit) {
    const std::string quantity = field.key == "area" ? "area" : "length";
    const auto evaluate_one = [&](const YAML::Node& node) -> std::optional<ex> {
        const auto value = evaluate(expression_text_of(node), constant_scope_, which + " " + quantity);
        if (value) check_positive(*value, location(node), which, quantity, unit);
        return value;
    };
    if (field.value.IsScalar()) {
        const auto value = evaluate_one(field.value);
        if (!value) return std::nullopt;
        return std::vector<ex>(segments, *value);
    }
    if (!field.value.IsSequence()) {
        error(location(field),
              "expected a number, expression or list for '" + field.key + "', got " + kind_of(field.value));
        return std::nullopt;
    }
    if (!lists_allowed) {
        error(location(field), "a list of " + which + " " + quantity +
                                   "s needs a single circuit; with several, give each circuit its own " + which);
        return std::nullopt;
    }
    if (field.value.size() != segments) {
        error(location(field), which + " lists " + std::to_string(field.value.size()) + " " + quantity +
                                   "s, but the circuit has " + std::to_string(segments) +
                                   (segments == 1 ? " segment" : " segments"));
        return std::nullopt;
    }
    std::vector<ex> values;
    bool ok = true;
    for (const auto& element : field.value) {
        if (!element.IsScalar()) {
            error(location(element),
                  "expected a number or expression for '" + field.key + "', got " + kind_of(element));
            ok = false;
            continue;
        }
        if (const auto value = evaluate_one(element))
            values.push_back(*value);
        else
            ok = false;
    }
    if (!ok) return std::nullopt;
    return values;
}

std::optional<ir::IronPath> SpecReader::build_iron_path(const IronPathSpec& spec, const ir::Circuit& circuit, bool lists_allowed) {
    const std::size_t segments = circuit.segment_count();
    ir::IronPath path;
    path.where = spec.where;
    const auto areas = read_segment_values(*spec.area, spec.which, segments, lists_allowed, "m^2");
    std::optional<std::vector<ex>> lengths = std::vector<ex>(segments, ex(1));
    if (spec.length) lengths = read_segment_values(*spec.length, spec.which, segments, lists_allowed, "m");
    if (!areas || !lengths) return std::nullopt;
    path.areas = *areas;
    path.lengths = *lengths;
    path.lengths_given = spec.length.has_value();
    return path;
}

}  // namespace ambc::spec::detail
