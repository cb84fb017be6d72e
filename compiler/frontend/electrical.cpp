// The electrical sections: amplifier, operating_point, eddy_currents and plant
// (dynamics paper), sensor and controller (ir/control.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "frontend/reader_core.hpp"
#include "ir/constant_value.hpp"

namespace ambc::spec::detail {

namespace {

// An expression's text as one line, each run of white space one space: a
// YAML block scalar keeps its line breaks, and the text is shown in comments
// of the generated code (G_V(s) = ..., C(s) = ...), which a line break ends.
std::string one_line(const std::string& text) {
    std::string out;
    for (const char c : text) {
        const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
        if (!space) out += c;
        else if (!out.empty() && out.back() != ' ') out += ' ';
    }
    if (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

}  // namespace

// A rational function of the Laplace variable s (or, for a discrete
// controller, of z), split exactly into numerator and denominator polynomials.
std::optional<ir::TransferFunction> SpecReader::read_transfer_function(const Field& field, RationalUse use) {
    const auto text = read_expression_text(field);
    if (!text) return std::nullopt;
    return read_transfer_function(*text, field.key, location(field), use);
}

std::optional<ir::TransferFunction> SpecReader::read_transfer_function(const ExpressionText& text, const std::string& key,
                                                                       const SourceLocation& where, RationalUse use) {
    NameScope scope;
    scope.parent = &constant_scope_;
    static const GiNaC::realsymbol laplace("s");
    static const GiNaC::realsymbol shift("z");
    const bool discrete = use == RationalUse::discrete_controller;
    const GiNaC::realsymbol& variable = discrete ? shift : laplace;
    const std::string name = discrete ? "z" : "s";
    scope.values[name] = variable;
    if (use != RationalUse::amplifier)  // the other variable is a slip, not a name
        scope.unavailable[discrete ? "s" : "z"] =
            discrete ? "a discrete controller is a function of z" : "a continuous controller is a function of s";
    const auto value = evaluate(text, scope);
    if (!value) return std::nullopt;
    const ex nd = GiNaC::normal(*value).numer_denom();
    const ex num = nd.op(0).expand();
    const ex den = nd.op(1).expand();
    if (!num.is_polynomial(variable) || !den.is_polynomial(variable)) {
        error(where, "'" + key + "' is not a rational function of " + name);
        return std::nullopt;
    }
    ir::TransferFunction tf;
    tf.source_text = one_line(text.text);
    tf.where = where;
    const int num_degree = num.degree(variable);
    const int den_degree = den.degree(variable);
    if (num.is_zero()) {
        error(where, "'" + key + "' is identically zero");
        return std::nullopt;
    }
    if (num_degree > den_degree) {
        const std::string degrees = "(numerator degree " + std::to_string(num_degree) + " above denominator degree " +
                                    std::to_string(den_degree);
        if (use == RationalUse::amplifier)
            error(where, "'" + key + "' is improper " + degrees + "): no amplifier has unbounded gain at high frequency");
        else if (use == RationalUse::controller)
            error(where, "'" + key + "' is improper " + degrees +
                             "): no controller has unbounded gain at high frequency (filter the derivative)");
        else
            error(where, "'" + key + "' is not causal " + degrees +
                             " in z): the command would need samples not yet taken");
        return std::nullopt;
    }
    const auto coefficient_ok = [&](const ex& c) {
        const ir::ConstantValue v = ir::evaluate_constant(c);
        if (v.status == ir::ConstantStatus::real) return true;
        const std::string quoted = "'" + key + "'";
        if (v.status == ir::ConstantStatus::unreliable)
            error(where, unreliable_message("a coefficient of " + quoted));
        else if (v.status == ir::ConstantStatus::too_large || v.status == ir::ConstantStatus::too_small)
            error(where, quoted + " has a coefficient outside the range of double precision (" + v.text + ")");
        else
            error(where, quoted + " has a coefficient that is not a real number");
        return false;
    };
    for (int k = 0; k <= num_degree; ++k) {
        const ex c = num.coeff(variable, k);
        if (!coefficient_ok(c)) return std::nullopt;
        tf.numerator.push_back(c);
    }
    for (int k = 0; k <= den_degree; ++k) {
        const ex c = den.coeff(variable, k);
        if (!coefficient_ok(c)) return std::nullopt;
        tf.denominator.push_back(c);
    }
    return tf;
}

void SpecReader::read_electrical(const Fields& top, const SourceLocation& root_where) {
    const Field* amplifier = top.find("amplifier");
    const Field* operating_point = top.find("operating_point");
    const Field* eddy = top.find("eddy_currents");
    const Field* plant = top.find("plant");
    if (amplifier == nullptr) {
        for (const Field* f : {operating_point, eddy, plant, top.find("sensor"), top.find("controller")})
            if (f != nullptr)
                error(location(f->key_node), "'" + f->key + "' needs an 'amplifier': it belongs to the electrical model");
        return;
    }
    ir::Electrical electrical;
    bool ok = true;
    const auto amp_map = read_map(*amplifier);
    if (!amp_map) return;
    {
        const Fields fields = read_fields(*amp_map, "amplifier", amplifier_keys);
        const SourceLocation where = location(*amplifier);
        electrical.amplifier.where = where;
        require(fields, "voltage_gain", "amplifier", where);
        require(fields, "current_gain", "amplifier", where);
        require(fields, "sense_resistance", "amplifier", where);
        ok = fields.find("voltage_gain") && fields.find("current_gain") && fields.find("sense_resistance");
        if (const Field* f = fields.find("voltage_gain")) {
            if (auto tf = read_transfer_function(*f)) electrical.amplifier.voltage_gain = *tf; else ok = false;
        }
        if (const Field* f = fields.find("current_gain")) {
            if (auto tf = read_transfer_function(*f)) electrical.amplifier.current_gain = *tf; else ok = false;
        }
        if (const Field* f = fields.find("sense_resistance")) {
            if (auto v = read_positive(*f, "amplifier", "ohm")) electrical.amplifier.sense_resistance = *v; else ok = false;
        }
        if (const Field* f = fields.find("bus_voltage")) {
            if (auto v = read_positive(*f, "amplifier", "V")) electrical.amplifier.bus_voltage = *v; else ok = false;
        }
        if (const Field* f = fields.find("sample_rate")) {
            if (auto v = read_positive(*f, "amplifier", "Hz")) electrical.amplifier.sample_rate = *v; else ok = false;
        }
    }
    if (!actuator_.coils.resistance) {
        error(location(amplifier->key_node), "an 'amplifier' needs the coil resistance ('coils: resistance')");
        ok = false;
    }
    const std::size_t set_count = actuator_.coils.sets.size();
    if (operating_point == nullptr) {
        error(location(amplifier->key_node),
              "an 'amplifier' needs an 'operating_point' with the bias current of every coil set");
        ok = false;
    } else if (const auto map = read_map(*operating_point)) {
        const Fields fields = read_fields(*map, "operating_point", operating_point_keys);
        electrical.operating_point.where = location(*operating_point);
        require(fields, "currents", "operating_point", electrical.operating_point.where);
        if (const Field* f = fields.find("currents")) {
            if (auto values = read_constant_list(*f, set_count, "one bias current per coil set")) {
                electrical.operating_point.currents = *values;
                for (std::size_t k = 0; k < set_count && k < values->size(); ++k) {
                    const bool failed = std::any_of(
                        actuator_.coils.sets[k].members.begin(), actuator_.coils.sets[k].members.end(),
                        [&](const ir::CoilSet::Member& m) {
                            return std::find(actuator_.coils.failed_poles.begin(), actuator_.coils.failed_poles.end(),
                                             m.pole) != actuator_.coils.failed_poles.end();
                        });
                    if (failed && !(*values)[k].is_zero()) {
                        error(location(*f), "coil set " + std::to_string(k + 1) +
                                                " has a failed coil: its bias current must be 0");
                        ok = false;
                    }
                }
            } else {
                ok = false;
            }
        } else {
            ok = false;
        }
    } else {
        ok = false;
    }
    if (eddy != nullptr) {
        if (const auto map = read_map(*eddy)) {
            const Fields fields = read_fields(*map, "eddy_currents", eddy_keys);
            ir::EddyCurrents e;
            e.where = location(*eddy);
            e.band_low = 1;
            e.band_high = 10000;
            e.tolerance = GiNaC::numeric(1, 100);
            require(fields, "coefficient", "eddy_currents", e.where);
            if (const Field* f = fields.find("coefficient")) {
                if (auto v = read_positive(*f, "eddy_currents", "s^(1/2)")) e.coefficient = *v; else ok = false;
            } else {
                ok = false;
            }
            if (const Field* f = fields.find("band")) {
                if (auto band = read_constant_list(*f, 2, "lowest and highest frequency in Hz")) {
                    e.band_low = (*band)[0];
                    e.band_high = (*band)[1];
                    const auto lo = real_value(e.band_low);
                    const auto hi = real_value(e.band_high);
                    if (!lo || !hi || *lo <= 0 || *hi <= *lo) {
                        error(location(*f), "'band' must be two frequencies 0 < low < high [Hz]");
                        ok = false;
                    }
                } else {
                    ok = false;
                }
            }
            if (const Field* f = fields.find("order")) {
                if (const auto order = read_integer(*f, 1, 20))
                    e.order = static_cast<int>(*order);
                else
                    ok = false;
            }
            if (const Field* f = fields.find("tolerance")) {
                if (auto v = read_positive(*f, "eddy_currents", "")) e.tolerance = *v; else ok = false;
            }
            electrical.eddy_currents = e;
        } else {
            ok = false;
        }
    }
    if (plant != nullptr) {
        if (const auto map = read_map(*plant)) {
            const Fields fields = read_fields(*map, "plant", plant_keys);
            ir::Plant pl;
            pl.where = location(*plant);
            require(fields, "inertia", "plant", pl.where);
            if (const Field* f = fields.find("inertia")) {
                if (auto values = read_constant_list(*f, actuator_.dofs.size(), "mass or inertia of every dof")) {
                    for (const auto& v : *values) {
                        if (const auto m = real_value(v); !m || *m <= 0) {
                            error(location(*f), "'inertia' entries must be positive");
                            ok = false;
                        }
                    }
                    pl.inertia = *values;
                } else {
                    ok = false;
                }
            } else {
                ok = false;
            }
            electrical.plant = pl;
        } else {
            ok = false;
        }
    }
    static_cast<void>(root_where);
    if (!read_control(top, electrical)) ok = false;
    if (ok) actuator_.electrical = std::move(electrical);
}

// One constant per dof: a single expression for all of them, or a list.
std::optional<std::vector<ex>> SpecReader::read_per_dof(const Field& field, const std::string& what) {
    const std::size_t dofs = actuator_.dofs.size();
    if (field.value.IsSequence()) return read_constant_list(field, dofs, what);
    auto value = read_constant(field);
    if (!value) return std::nullopt;
    if (!real_value(*value)) {
        error(location(field), "'" + field.key + "' is not a real number");
        return std::nullopt;
    }
    return std::vector<ex>(dofs, *value);
}

// Every entry of a per-dof list > 0, each reported at the list (its entries have no keys).
bool SpecReader::check_all_positive(const Field& field, const std::vector<ex>& values, const std::string& owner,
                                    const std::string& unit) {
    bool ok = true;
    for (std::size_t k = 0; k < values.size(); ++k) {
        const double v = *real_value(values[k]);
        if (v > 0) continue;
        error(location(field), owner + " has a non-positive " + field.key +
                                   (values.size() > 1 ? " for dof '" + actuator_.dofs[k].name + "'" : "") + " (" +
                                   format_g(v) + " " + unit + ")");
        ok = false;
    }
    return ok;
}

std::optional<ir::Sensor> SpecReader::read_sensor(const Field& field) {
    const auto map = read_map(field);
    if (!map) return std::nullopt;
    const Fields fields = read_fields(*map, "sensor", sensor_keys);
    ir::Sensor sensor;
    sensor.where = location(field.key_node);
    require(fields, "gain", "sensor", location(field));
    bool ok = fields.find("gain") != nullptr;
    if (const Field* f = fields.find("gain")) {
        if (auto v = read_per_dof(*f, "one sensor gain per dof")) {
            ok = check_all_positive(*f, *v, "sensor", "V/m") && ok;
            sensor.gain = *v;
        } else {
            ok = false;
        }
    }
    sensor.bandwidth_hz.assign(actuator_.dofs.size(), std::nullopt);
    if (const Field* f = fields.find("bandwidth")) {
        if (auto v = read_per_dof(*f, "one sensor bandwidth per dof")) {
            ok = check_all_positive(*f, *v, "sensor", "Hz") && ok;
            for (std::size_t k = 0; k < v->size(); ++k) sensor.bandwidth_hz[k] = (*v)[k];
        } else {
            ok = false;
        }
    }
    if (!ok) return std::nullopt;
    return sensor;
}

// kp + ki/s + kd s/(1 + s/(2 pi f_d)), exactly.
std::optional<ir::TransferFunction> SpecReader::read_pid(const Field& field) {
    const auto map = read_map(field);
    if (!map) return std::nullopt;
    const Fields fields = read_fields(*map, "pid", pid_keys);
    bool ok = true;
    std::map<std::string, ex> gain;
    std::string text;
    for (const char* key : {"kp", "ki", "kd", "derivative_cutoff"}) {
        const Field* f = fields.find(key);
        if (f == nullptr) continue;
        auto v = read_constant(*f);
        const auto number = v ? real_value(*v) : std::nullopt;
        if (!v) {
            ok = false;
            continue;
        }
        if (!number) {
            error(location(*f), "'" + std::string(key) + "' is not a real number");
            ok = false;
            continue;
        }
        const bool cutoff = std::string(key) == "derivative_cutoff";
        if (cutoff ? *number <= 0 : *number < 0) {
            error(location(*f), cutoff ? "pid has a non-positive derivative_cutoff (" + format_g(*number) + " Hz)"
                                       : "'" + std::string(key) + "' of a pid must not be negative (" + format_g(*number) +
                                             "): the controller's input is already the error -y, so positive gains restore");
            ok = false;
            continue;
        }
        gain[key] = *v;
        text += (text.empty() ? "" : ", ") + std::string(key) + " = " + one_line(expression_text_of(f->value).text) +
                (cutoff ? " Hz" : "");
    }
    if (!ok) return std::nullopt;
    const auto value = [&](const char* key) { return gain.count(key) ? gain.at(key) : ex(0); };
    const SourceLocation where = location(field);
    if (value("kp").is_zero() && value("ki").is_zero() && value("kd").is_zero()) {
        error(where, "a pid needs a nonzero 'kp', 'ki' or 'kd'");
        return std::nullopt;
    }
    const bool has_derivative = !value("kd").is_zero();
    if (has_derivative && !gain.count("derivative_cutoff")) {
        error(where, "a pid with a derivative ('kd') needs 'derivative_cutoff' [Hz]: a pure derivative has unbounded "
                     "gain at high frequency");
        return std::nullopt;
    }
    if (!has_derivative && gain.count("derivative_cutoff")) {
        error(location(*fields.find("derivative_cutoff")),
              "'derivative_cutoff' filters the derivative, and this pid has none ('kd' is 0 or absent)");
        return std::nullopt;
    }
    static const GiNaC::realsymbol laplace("s_pid");
    ex law = value("kp") + value("ki") / laplace;
    if (has_derivative)
        law += value("kd") * laplace / (1 + laplace / (2 * GiNaC::Pi * gain.at("derivative_cutoff")));
    const ex nd = GiNaC::normal(law).numer_denom();
    const ex num = nd.op(0).expand(), den = nd.op(1).expand();
    ir::TransferFunction tf;
    tf.where = where;
    tf.source_text = "PID(" + text + ")";
    for (int k = 0; k <= num.degree(laplace); ++k) tf.numerator.push_back(num.coeff(laplace, k));
    for (int k = 0; k <= den.degree(laplace); ++k) tf.denominator.push_back(den.coeff(laplace, k));
    return tf;
}

// One of `pid`, `transfer_function`, `discrete` (the caller has checked that exactly one is there).
std::optional<Law> SpecReader::read_law(const Field& field) {
    Law law;
    if (field.key == "pid") {
        auto tf = read_pid(field);
        if (!tf) return std::nullopt;
        law.tf = *tf;
        return law;
    }
    const bool discrete = field.key == "discrete";
    auto tf = read_transfer_function(field, discrete ? RationalUse::discrete_controller : RationalUse::controller);
    if (!tf) return std::nullopt;
    law.tf = *tf;
    law.domain = discrete ? ir::ControllerDomain::discrete : ir::ControllerDomain::continuous;
    return law;
}

// The single law key among `allowed` of a map, or nullptr (reported).
const Field* SpecReader::single_law(const Fields& fields, const std::vector<std::string>& allowed, const std::string& owner,
                                    const SourceLocation& where) {
    const Field* found = nullptr;
    std::string names;
    for (std::size_t i = 0; i < allowed.size(); ++i)
        names += (i == 0 ? "'" : i + 1 == allowed.size() ? " or '" : ", '") + allowed[i] + "'";
    for (const auto& f : fields.all()) {
        if (std::find(allowed.begin(), allowed.end(), f.key) == allowed.end()) continue;
        if (found != nullptr) {
            error(location(f.key_node), owner + " takes one of " + names + ", not both '" + found->key + "' and '" + f.key + "'");
            return nullptr;
        }
        found = &f;
    }
    if (found == nullptr) {
        bool misspelt = false;
        for (const auto& key : allowed) misspelt = misspelt || fields.given_or_misspelt(key);
        if (!misspelt) error(where, owner + " needs one of " + names);
    }
    return found;
}

std::optional<ir::Controller> SpecReader::read_controller(const Field& field) {
    const auto map = read_map(field);
    if (!map) return std::nullopt;
    const Fields fields = read_fields(*map, "controller", controller_keys);
    ir::Controller c;
    c.where = location(field.key_node);
    const std::vector<std::string> forms = {"pid", "transfer_function", "discrete", "dofs", "matrix"};
    const Field* form = single_law(fields, forms, "a 'controller'", c.where);
    if (form == nullptr) return std::nullopt;
    c.form = form->key;
    const std::size_t dofs = actuator_.dofs.size();
    const auto zero = [] {
        ir::TransferFunction tf;
        tf.numerator = {ex(0)};
        tf.denominator = {ex(1)};
        tf.source_text = "0";
        return tf;
    };
    const Field* domain = fields.find("domain");
    if (domain != nullptr && form->key != "matrix") {
        error(location(domain->key_node), "'domain' applies only to 'matrix' (the other forms say their own domain)");
        return std::nullopt;
    }
    bool ok = true;
    if (form->key == "pid" || form->key == "transfer_function" || form->key == "discrete") {
        const auto law = read_law(*form);
        if (!law) return std::nullopt;
        c.domain = law->domain;
        c.matrix.assign(dofs, std::vector<ir::TransferFunction>(dofs, zero()));
        for (std::size_t k = 0; k < dofs; ++k) c.matrix[k][k] = law->tf;
    } else if (form->key == "dofs") {
        const auto laws = read_map(*form);
        if (!laws) return std::nullopt;
        c.matrix.assign(dofs, std::vector<ir::TransferFunction>(dofs, zero()));
        std::vector<std::string> names;
        for (const auto& d : actuator_.dofs) names.push_back(d.name);
        const Fields per_dof = read_fields(*laws, "the controller's 'dofs'", names);
        std::optional<std::pair<std::string, ir::ControllerDomain>> first_domain;
        for (std::size_t k = 0; k < dofs; ++k) {
            const Field* entry = per_dof.find(names[k]);
            if (entry == nullptr) {
                if (!per_dof.given_or_misspelt(names[k]))
                    error(location(form->key_node), "the controller's 'dofs' has no law for dof '" + names[k] + "'");
                ok = false;
                continue;
            }
            const auto law_map = read_map(*entry);
            if (!law_map) {
                ok = false;
                continue;
            }
            const Fields law_fields = read_fields(*law_map, "the law of dof '" + names[k] + "'", controller_law_keys);
            const Field* law_field = single_law(law_fields, controller_law_keys, "the law of dof '" + names[k] + "'",
                                                location(*entry));
            if (law_field == nullptr) {
                ok = false;
                continue;
            }
            const auto law = read_law(*law_field);
            if (!law) {
                ok = false;
                continue;
            }
            if (first_domain && first_domain->second != law->domain) {
                error(location(law_field->key_node),
                      "every law of a controller must be in one domain: dof '" + first_domain->first + "' has a " +
                          (first_domain->second == ir::ControllerDomain::discrete ? "discrete" : "continuous") +
                          " one, dof '" + names[k] + "' a " +
                          (law->domain == ir::ControllerDomain::discrete ? "discrete" : "continuous") + " one");
                ok = false;
                continue;
            }
            if (!first_domain) first_domain = {names[k], law->domain};
            c.domain = law->domain;
            c.matrix[k][k] = law->tf;
        }
    } else {  // matrix
        if (domain != nullptr) {
            const auto text = domain->value.IsScalar() ? domain->value.Scalar() : std::string();
            if (text == "z") {
                c.domain = ir::ControllerDomain::discrete;
            } else if (text != "s") {
                error(location(*domain), "expected 's' or 'z' for 'domain', got " +
                                             (domain->value.IsScalar() ? "'" + text + "'" : kind_of(domain->value)));
                return std::nullopt;
            }
        }
        const auto rows = read_list(*form);
        if (!rows) return std::nullopt;
        if (rows->size() == 0) {
            error(location(*form), "'matrix' is empty: it needs a row per command");
            return std::nullopt;
        }
        const RationalUse use = c.domain == ir::ControllerDomain::discrete ? RationalUse::discrete_controller
                                                                            : RationalUse::controller;
        std::size_t r = 0;
        for (const auto& row : *rows) {
            ++r;
            if (!row.IsSequence()) {
                error(location(row), "expected a list for each row of 'matrix', got " + kind_of(row));
                ok = false;
                continue;
            }
            if (row.size() != dofs) {
                error(location(row), "row " + std::to_string(r) + " of 'matrix' has " + std::to_string(row.size()) +
                                         " entries, expected " + std::to_string(dofs) + " (one per dof)");
                ok = false;
                continue;
            }
            std::vector<ir::TransferFunction> entries;
            for (const auto& element : row) {
                if (!element.IsScalar()) {
                    error(location(element), "expected a number or expression in 'matrix', got " + kind_of(element));
                    ok = false;
                    entries.push_back(zero());
                    continue;
                }
                const ExpressionText text = expression_text_of(element);
                // A zero entry is allowed in a matrix (no coupling); elsewhere it is an error.
                const auto plain = evaluate(text, constant_scope_with_variable(use));
                if (plain && plain->is_zero()) {
                    entries.push_back(zero());
                    continue;
                }
                if (!plain) {
                    ok = false;
                    entries.push_back(zero());
                    continue;
                }
                auto tf = read_transfer_function(text, "matrix", location(element), use);
                if (!tf) ok = false;
                entries.push_back(tf ? *tf : zero());
            }
            // The closed loop realises each row over its exact common
            // denominator: a row without one is refused here, not first by
            // `compile`, so `check` refuses it too.
            static const GiNaC::symbol variable("controller_variable");
            if (const ir::RowDenominator d = ir::row_common_denominator(entries, variable); !d.common) {
                error(entries[d.failing_entry].where, ir::irrational_row_message(r));
                ok = false;
            }
            c.matrix.push_back(entries);
        }
    }
    if (!ok) return std::nullopt;
    if (c.domain == ir::ControllerDomain::discrete) c.where = location(form->key_node);
    if (const Field* f = fields.find("distribution")) {
        c.distribution_where = location(*f);
        if (!read_distribution(*f, c)) return std::nullopt;
    } else if (c.matrix.size() != dofs) {
        error(location(form->key_node), "a controller with " + std::to_string(c.matrix.size()) + " commands for " +
                                            std::to_string(dofs) + " dof" + (dofs == 1 ? "" : "s") +
                                            " needs a 'distribution' (which amplifiers each command drives)");
        return std::nullopt;
    }
    return c;
}

NameScope SpecReader::constant_scope_with_variable(RationalUse use) {
    NameScope scope;
    scope.parent = &constant_scope_;
    static const GiNaC::realsymbol probe("controller_variable");
    const std::string name = use == RationalUse::discrete_controller ? "z" : "s";
    scope.values[name] = probe;
    return scope;
}

// V_ref = T u: a row per coil set, a column per command.
bool SpecReader::read_distribution(const Field& field, ir::Controller& c) {
    const auto rows = read_list(field);
    if (!rows) return false;
    const std::size_t sets = actuator_.coils.sets.size();
    const std::size_t commands = c.matrix.size();
    if (rows->size() != sets) {
        error(location(field), "'distribution' needs " + std::to_string(sets) + " rows (one per coil set), got " +
                                   std::to_string(rows->size()));
        return false;
    }
    bool ok = true;
    std::size_t r = 0;
    for (const auto& row : *rows) {
        ++r;
        if (!row.IsSequence()) {
            error(location(row), "expected a list for each row of 'distribution', got " + kind_of(row));
            ok = false;
            continue;
        }
        if (row.size() != commands) {
            error(location(row), "row " + std::to_string(r) + " of 'distribution' has " + std::to_string(row.size()) +
                                     " entries, expected " + std::to_string(commands) + " (one per controller command)");
            ok = false;
            continue;
        }
        std::vector<ex> values;
        for (const auto& element : row) {
            if (!element.IsScalar()) {
                error(location(element), "expected a number or expression in 'distribution', got " + kind_of(element));
                ok = false;
                continue;
            }
            const auto value = evaluate(expression_text_of(element), constant_scope_);
            if (!value) {
                ok = false;
                continue;
            }
            if (!real_value(*value)) {
                error(location(element), "entry of 'distribution' is not a real number");
                ok = false;
                continue;
            }
            values.push_back(*value);
        }
        const auto& set = actuator_.coils.sets[r - 1];
        const bool failed = std::any_of(set.members.begin(), set.members.end(), [&](const ir::CoilSet::Member& m) {
            return std::find(actuator_.coils.failed_poles.begin(), actuator_.coils.failed_poles.end(), m.pole) !=
                   actuator_.coils.failed_poles.end();
        });
        if (ok && failed && std::any_of(values.begin(), values.end(), [](const ex& v) { return !v.is_zero(); })) {
            error(location(row), "coil set " + std::to_string(r) + " has a failed coil: its row of 'distribution' must be 0");
            ok = false;
        }
        c.distribution.push_back(values);
    }
    if (!ok) return false;
    for (std::size_t k = 0; k < commands; ++k) {
        bool any = false;
        for (const auto& row : c.distribution) any = any || !row[k].is_zero();
        if (!any) {
            error(location(field), "command " + std::to_string(k + 1) + " drives no amplifier: column " +
                                       std::to_string(k + 1) + " of 'distribution' is 0");
            ok = false;
        }
    }
    return ok;
}

bool SpecReader::read_control(const Fields& top, ir::Electrical& electrical) {
    const Field* sensor = top.find("sensor");
    const Field* controller = top.find("controller");
    if (sensor == nullptr && controller == nullptr) return true;
    bool ok = true;
    if (sensor != nullptr) {
        if (auto s = read_sensor(*sensor)) electrical.sensor = *s; else ok = false;
    }
    if (controller != nullptr) {
        if (auto c = read_controller(*controller)) {
            if (c->domain == ir::ControllerDomain::discrete && !electrical.amplifier.sample_rate) {
                error(c->where, "a discrete controller needs 'amplifier: sample_rate': z is one sample period");
                ok = false;
            }
            electrical.controller = *c;
        } else {
            ok = false;
        }
    }
    if (controller != nullptr && sensor == nullptr) {
        error(location(controller->key_node), "a 'controller' needs a 'sensor': its input is the measured position");
        ok = false;
    }
    if (sensor != nullptr && controller == nullptr) {
        error(location(sensor->key_node), "a 'sensor' needs a 'controller': without one there is no loop to close");
        ok = false;
    }
    if (controller != nullptr && !top.find("plant")) {
        error(location(controller->key_node),
              "a 'controller' needs a 'plant' (the mass or inertia of every dof) to close the loop round the rotor");
        ok = false;
    }
    return ok;
}

}  // namespace ambc::spec::detail
