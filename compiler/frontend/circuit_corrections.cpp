// What the ideal magnetic circuit leaves out (issue 16): iron of finite
// permeability in series with each gap (iron.permeability, iron.path_length,
// iron.path_area), fringing (`fringing`) and slot leakage (`leakage`).
// Absent, the actuator is the papers' ideal circuit, exactly as before.
#include <fmt/format.h>

#include "frontend/reader_core.hpp"
#include "ir/constant_value.hpp"

namespace ambc::spec::detail {

// One value for every pole, or a list with one per pole, each checked to be
// positive (or, with `zero_allowed`, non-negative).
std::optional<std::vector<ex>> SpecReader::read_per_pole(const Field& field, const std::string& owner,
                                                         const std::string& unit) {
    const std::size_t n = actuator_.poles.size();
    std::vector<ex> values;
    if (field.value.IsSequence()) {
        if (!poles_complete_) return std::nullopt;  // the count would only echo an earlier error
        auto list = read_constant_list(field, n, "one per pole");
        if (!list) return std::nullopt;
        values = std::move(*list);
        bool ok = true;
        for (std::size_t j = 0; j < n; ++j) {
            const auto before = diagnostics_.size();
            check_positive(values[j], location(field.value[j]), owner, field.key, unit,
                           fmt::format(" for pole {}", j + 1));
            ok = ok && diagnostics_.size() == before;
        }
        if (!ok) return std::nullopt;
        return values;
    }
    const auto value = read_positive(field, owner, unit);
    if (!value) return std::nullopt;
    return std::vector<ex>(n, *value);
}

void SpecReader::read_iron_permeability(const Fields& fields) {
    const Field* mu = fields.find("permeability");
    const Field* length = fields.find("path_length");
    const Field* area = fields.find("path_area");
    if (!mu) {
        for (const Field* f : {length, area})
            if (f) error(location(*f), "'iron." + f->key + "' is the path of finite-permeability iron: it needs iron.permeability");
        return;
    }
    const auto value = read_constant(*mu);
    if (!value) return;
    if (const auto v = real_value(*value); !v || *v < 1) {
        error(location(*mu), v ? fmt::format("iron permeability {} is below 1: it is the relative permeability "
                                              "mu_r of the iron (about 1000 to 10000 for electrical steel)", format_g(*v))
                               : std::string("iron permeability is not a real number"));
        return;
    }
    if (!length) {
        error(location(*mu), "iron.permeability needs iron.path_length: the length of iron in series with each "
                             "pole's gap (its leg and its share of back iron and journal) [m]");
        return;
    }
    const auto lengths = read_per_pole(*length, "iron", "m");
    std::optional<std::vector<ex>> areas;
    if (area) {
        areas = read_per_pole(*area, "iron", "m^2");
    } else {
        areas.emplace();
        for (const auto& pole : actuator_.poles) areas->push_back(pole.area);
    }
    if (!lengths || !areas) return;
    actuator_.iron.permeability = *value;
    actuator_.iron.path_lengths = *lengths;
    actuator_.iron.path_areas = *areas;
}

void SpecReader::read_fringing(const Field& field) {
    const auto map = read_map(field);
    if (!map) return;
    const Fields fields = read_fields(*map, "fringing", fringing_keys);
    for (const char* key : {"factor", "width", "length"}) require(fields, key, "fringing", location(field));
    const Field* factor = fields.find("factor");
    const Field* width = fields.find("width");
    const Field* length = fields.find("length");
    if (!factor || !width || !length) return;
    ir::Fringing fringing;
    fringing.where = location(field);
    const auto k = read_constant(*factor);
    if (!k) return;
    if (const auto v = real_value(*k); !v || *v < 0 || *v > 10) {
        error(location(*factor), v ? fmt::format("fringing factor {} is outside 0 to 10 (the multiple of the "
                                                 "textbook edge permeance; 1 is the textbook's)", format_g(*v))
                                   : std::string("fringing factor is not a real number"));
        return;
    }
    fringing.factor = *k;
    const auto widths = read_per_pole(*width, "fringing", "m");
    const auto lengths = read_per_pole(*length, "fringing", "m");
    std::optional<std::vector<ex>> reaches;
    if (const Field* reach = fields.find("reach")) reaches = read_per_pole(*reach, "fringing", "m");
    if (!widths || !lengths || (fields.find("reach") && !reaches)) return;
    fringing.widths = *widths;
    fringing.lengths = *lengths;
    // Without a reach, half the face's width: where the fringes of two poles
    // whose slot is as wide as a pole meet (model/pole_path.hpp).
    if (reaches) {
        fringing.reaches = std::move(*reaches);
    } else {
        for (const auto& w : fringing.widths) fringing.reaches.push_back(w / 2);
    }
    actuator_.fringing = std::move(fringing);
}

void SpecReader::read_leakage(const Field& field) {
    const auto map = read_map(field);
    if (!map) return;
    const Fields fields = read_fields(*map, "leakage", leakage_keys);
    require(fields, "permeance", "leakage", location(field));
    const Field* permeance = fields.find("permeance");
    if (!permeance) return;
    const auto value = read_constant(*permeance);
    if (!value) return;
    const auto v = real_value(*value);
    if (!v || *v < 0) {
        error(location(*permeance), v ? fmt::format("leakage has a negative permeance ({} H)", format_g(*v))
                                      : std::string("leakage permeance is not a real number"));
        return;
    }
    actuator_.leakage = ir::Leakage{*value, location(field)};
}

}  // namespace ambc::spec::detail
