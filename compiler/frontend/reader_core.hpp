// The spec reader's insides, shared by its files: the reader core
// (reader_core.cpp: positions, fields, diagnostics, expressions, the one
// integer reader) and one file per section of a spec (spec_reader.cpp: the
// top level, name, dofs, parameters; poles.cpp; circuits_and_coils.cpp;
// iron_and_linearization.cpp; circuit_corrections.cpp: finite iron,
// fringing, leakage; inverse.cpp; electrical.cpp: amplifier,
// operating point, eddy currents, plant, sensor and controller).
// Nothing outside compiler/frontend/ includes this: spec_reader.hpp is the
// front end's interface.
#pragma once

#include <ginac/ginac.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/expression_parser.hpp"
#include "frontend/spec_reader.hpp"
#include "ir/actuator.hpp"

namespace ambc::spec::detail {

using GiNaC::ex;

// Names become C++ identifiers and file names (<name>_power_optimal.hpp must
// stay under the 255 bytes a file name may have).
inline constexpr std::size_t max_name_length = 64;

// Macros of the C and C++ standard library headers (errno, EOF, M_PI, linux,
// ...): a name that is one breaks every generated header included after it.
const std::set<std::string_view>& standard_macros();
// Names the runtime (runtime/include/ambc/) declares in namespace ambc: a spec
// called one of them would put `namespace ambc::<name>` over it.
const std::set<std::string_view>& runtime_names();
bool is_identifier(std::string_view s);
// Spec names become C++ names in the generated header.
bool is_cpp_keyword(std::string_view s);
// Names a parameter or dof may not take, because expressions already give them a meaning.
bool is_reserved_name(const std::string& s);
// "a scalar", "a list", "a map", "nothing": for "expected ..., got ..." messages.
std::string kind_of(const YAML::Node& node);
bool is_valid_utf8(std::string_view s);
std::string format_g(double value);
// The value of a constant as every later stage sees it (ir/constant_value.hpp);
// nullopt when it is not a real number a double holds.
std::optional<double> real_value(const ex& e);
std::string unreliable_message(const std::string& what);
bool has_symbols(const ex& e);

// The keys each map of a spec may have (docs/spec.md).
inline const std::vector<std::string> top_level_keys = {"name",    "title",    "parameters", "dofs", "pole_defaults",
                                                        "poles",   "circuits", "coils",      "iron",
                                                        "amplifier", "operating_point", "eddy_currents", "plant",
                                                        "linearization", "faults", "inverse", "sensor", "controller",
                                                        "fringing", "leakage", "geometry"};
inline const std::vector<std::string> amplifier_keys = {"voltage_gain", "current_gain", "sense_resistance", "bus_voltage",
                                                        "sample_rate"};
inline const std::vector<std::string> operating_point_keys = {"currents"};
inline const std::vector<std::string> eddy_keys = {"coefficient", "band", "order", "tolerance"};
inline const std::vector<std::string> plant_keys = {"inertia"};
inline const std::vector<std::string> sensor_keys = {"gain", "bandwidth"};
inline const std::vector<std::string> controller_law_keys = {"pid", "transfer_function", "discrete"};
inline const std::vector<std::string> controller_keys = {"pid", "transfer_function", "discrete", "dofs", "matrix", "domain",
                                                         "distribution"};
inline const std::vector<std::string> pid_keys = {"kp", "ki", "kd", "derivative_cutoff"};
inline const std::vector<std::string> linearization_keys = {"bias", "starts", "seed"};
inline const std::vector<std::string> pole_keys = {"label", "angle", "gap", "area", "turns", "ring"};
inline const std::vector<std::string> pole_default_keys = {"angle", "gap", "area", "turns"};
inline const std::vector<std::string> ring_keys = {"count", "first_angle", "gap", "area", "turns"};
inline const std::vector<std::string> dof_keys = {"name", "nominal", "kind"};
inline const std::vector<std::string> circuit_keys = {"poles", "back_iron", "journal"};
inline const std::vector<std::string> coils_keys = {"sets", "failed", "null_space", "resistance"};
inline const std::vector<std::string> iron_keys = {"saturation", "back_iron", "journal", "permeability", "path_length",
                                                   "path_area"};
inline const std::vector<std::string> fringing_keys = {"factor", "width", "length", "reach"};
inline const std::vector<std::string> leakage_keys = {"permeance"};
inline const std::vector<std::string> iron_path_keys = {"area", "length"};
inline const std::vector<std::string> inverse_keys = {"kind",         "bias",         "weights",
                                                      "force_max",    "angles",       "magnitudes",
                                                      "flux_limited", "flux_limited_angles", "flux_limited_magnitudes"};
inline const std::vector<std::string> geometry_keys = {"rotor_radius", "pole_width", "slot_depth", "back_iron",
                                                       "stack_length", "shaft_radius", "coil_fill"};
inline const std::vector<std::string> bias_keys = {"scheme", "magnitude"};

struct Field {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
};

class Fields {
public:
    void add(Field field) { fields_.push_back(std::move(field)); }
    // An unknown key that is probably `key` misspelt: then "missing key"
    // would only repeat the "unknown key" message in other words.
    void note_misspelling_of(const std::string& key) { misspelt_.insert(key); }
    [[nodiscard]] bool given_or_misspelt(const std::string& key) const {
        return find(key) != nullptr || misspelt_.count(key) != 0;
    }
    [[nodiscard]] const Field* find(std::string_view key) const {
        for (const auto& field : fields_)
            if (field.key == key) return &field;
        return nullptr;
    }
    [[nodiscard]] const std::vector<Field>& all() const { return fields_; }

private:
    std::vector<Field> fields_;
    std::set<std::string> misspelt_;
};

// An expression as it stands in the file.
struct ExpressionText {
    std::string text;
    SourceLocation where;  // its first character
    // The text is a verbatim copy of the source line from `where` on, so an
    // offset into it is a column offset. Not so for a scalar folded over
    // several lines or one with escapes; errors in those point at its start.
    bool verbatim = true;
};

struct PoleKeys {
    std::optional<ExpressionText> gap;
    std::optional<ExpressionText> area;
    std::optional<ExpressionText> turns;
};

// A back_iron or journal map, not yet evaluated: a shared one is evaluated
// once per circuit that uses it.
struct IronPathSpec {
    std::string which;  // "back_iron" or "journal"
    std::optional<Field> area;
    std::optional<Field> length;
    SourceLocation where;
};

// A map entry of `dofs`, kept for the second pass.
struct DofEntry {
    Fields fields;
    std::optional<std::size_t> dof_index;  // into Actuator::dofs, if the name was valid
};

struct CircuitEntry {
    ir::Circuit circuit;
    std::vector<SourceLocation> pole_where;  // of each entry of circuit.poles
    std::optional<IronPathSpec> back_iron;
    std::optional<IronPathSpec> journal;
};

// What a transfer function is for: the wording of "improper".
enum class RationalUse { amplifier, controller, discrete_controller };

struct Law {
    ir::TransferFunction tf;
    ir::ControllerDomain domain = ir::ControllerDomain::continuous;
};

// One spec being read. Each member function reports what is wrong through
// error() and carries on, so that read() throws every diagnostic at once.
class SpecReader {
public:
    SpecReader(const std::string& text, std::string file_name);
    ir::Actuator read();

private:
    std::string file_;
    std::string source_;
    std::vector<std::string> lines_;
    std::vector<Diagnostic> diagnostics_;
    ir::Actuator actuator_;

    // Parameters, dof nominals, angles, ring counts and iron: constants.
    NameScope constant_scope_;
    // Gap, area and turns: constants and dofs; each pole adds its theta.
    NameScope pole_scope_;
    std::map<std::string, ExpressionText> pole_defaults_;
    // Defaults given but not as an expression (reported): poles without the
    // key are not "missing" it.
    std::set<std::string> unusable_defaults_;
    std::vector<IronPathSpec> iron_paths_;  // iron's own back_iron/journal
    // Pole numbers in circuits and coils mean what the user thinks only if
    // every pole entry produced its poles; otherwise checks on them would
    // report errors that are only echoes of the first.
    bool poles_complete_ = true;
    bool gaps_complete_ = true;

    // ---- reader_core.cpp: positions and diagnostics ----------------------
    [[nodiscard]] SourceLocation at(const YAML::Mark& mark) const;
    [[nodiscard]] bool is_quoted(const YAML::Node& node) const;
    [[nodiscard]] SourceLocation location(const YAML::Node& node) const;
    [[nodiscard]] SourceLocation location(const Field& field) const;
    void error(SourceLocation where, std::string message);
    void finish();

    // ---- reader_core.cpp: unclosed quotes --------------------------------
    [[nodiscard]] std::size_t offset_of(int line, int column) const;
    [[nodiscard]] bool quote_closes(std::size_t offset) const;
    [[nodiscard]] SourceLocation position_of(std::size_t offset) const;
    [[nodiscard]] std::optional<SourceLocation> unclosed_quote_in(const YAML::Node& node) const;
    [[nodiscard]] std::optional<SourceLocation> unclosed_quote() const;

    // ---- reader_core.cpp: fields, values, names --------------------------
    Fields read_fields(const YAML::Node& map, const std::string& context, const std::vector<std::string>& allowed);
    void require(const Fields& fields, const std::string& key, const std::string& context, const SourceLocation& where);
    std::optional<std::string> read_string(const Field& field);
    std::optional<YAML::Node> read_list(const Field& field);
    std::optional<YAML::Node> read_map(const Field& field);
    [[nodiscard]] ExpressionText expression_text_of(const YAML::Node& scalar) const;
    std::optional<ExpressionText> read_expression_text(const Field& field);
    std::optional<ex> evaluate(const ExpressionText& expression, const NameScope& scope,
                               const std::string& what = "the value");
    static ex settle_parts(const ex& e, bool& reliable);
    std::optional<ex> read_constant(const Field& field, const std::string& what = "");
    std::optional<long> read_integer(const Field& field, long low, long high);
    void check_positive(const ex& value, const SourceLocation& where, const std::string& owner,
                        const std::string& quantity, const std::string& unit, const std::string& qualifier = "");
    std::optional<ex> read_positive(const Field& field, const std::string& owner, const std::string& unit);
    std::optional<std::vector<ex>> read_constant_list(const Field& field, std::size_t expected_size,
                                                      const std::string& what);
    bool fits_pole_count(const YAML::Node& list, const SourceLocation& where, const std::string& what,
                         const std::string& entries = "poles");
    std::optional<int> read_pole_number(const YAML::Node& node, const std::string& list_key, const std::string& owner,
                                        bool allow_sign);
    bool check_identifier(const std::string& name, const SourceLocation& where);
    bool check_name(const std::string& name, const SourceLocation& where, const std::string& what);

    // ---- spec_reader.cpp: the top level, name, dofs, parameters ----------
    void read_spec(const YAML::Node& root);
    void read_name(const Field& field);
    std::vector<DofEntry> read_dof_names(const YAML::Node& dofs);
    void read_dof_details(const std::vector<DofEntry>& entries);
    void read_parameters(const Field& field);
    void check_dofs_used();

    // ---- poles.cpp: pole_defaults, poles, rings ---------------------------
    void read_pole_defaults(const Field& field);
    std::optional<ExpressionText> pole_key(const Fields& fields, const std::string& key);
    void report_missing_keys(const Fields& fields, const SourceLocation& where, const std::string& owner);
    PoleKeys read_pole_keys(const Fields& fields);
    void read_poles(const Field& field);
    void read_single_pole(const Fields& fields, const SourceLocation& where);
    void read_ring(const Field& field, const SourceLocation& where);
    void add_pole(const std::string& label, const std::optional<ex>& angle, bool angle_failed, const PoleKeys& keys,
                  const SourceLocation& where);
    std::optional<ex> read_pole_constant(const ExpressionText& text, const NameScope& scope, const std::string& owner,
                                         const std::string& key);
    [[nodiscard]] bool depends_on_dof(const ex& e) const;
    [[nodiscard]] std::optional<ex> at_nominal(const ex& e, std::string& why_undefined) const;
    void warn_about_repeated_poles();

    // ---- circuits_and_coils.cpp: magnetic circuits, coil sets, failed coils
    void read_circuits(const Field* field, const Field* poles_field);
    std::optional<CircuitEntry> read_circuit(const YAML::Node& entry);
    void read_coils(const Field* field);
    void read_coil_sets(const Field& field, std::vector<bool>& in_a_set);
    void read_failed(const Field& field);

    // ---- iron_and_linearization.cpp: iron, bias linearization (bias paper §3-5)
    std::optional<IronPathSpec> read_iron_path_spec(const Field& field);
    void read_iron(const Field& field);
    void check_saturation_scale(const ex& saturation, const SourceLocation& where);
    std::optional<std::vector<ex>> read_segment_values(const Field& field, const std::string& which,
                                                       std::size_t segments, bool lists_allowed,
                                                       const std::string& unit);
    std::optional<ir::IronPath> build_iron_path(const IronPathSpec& spec, const ir::Circuit& circuit, bool lists_allowed);
    void read_linearization(const Field* field, const Field* faults, const SourceLocation& root_where);

    // ---- circuit_corrections.cpp: finite iron, fringing, leakage (issue 16)
    std::optional<std::vector<ex>> read_per_pole(const Field& field, const std::string& owner, const std::string& unit);
    void read_iron_permeability(const Fields& fields);
    void read_fringing(const Field& field);
    void read_leakage(const Field& field);

    // ---- inverse.cpp: the power-optimal look-up table (docs/spec.md) ------
    void read_inverse(const Field& field);
    bool read_bias(const Field& field, ir::PowerOptimalInverse& inverse);
    bool read_weights(const Field& field, ir::PowerOptimalInverse& inverse);
    bool table_fits(const ir::PowerOptimalInverse& inverse, const Fields& fields);

    // ---- electrical.cpp: amplifier, operating point, eddy currents, plant,
    // sensor and controller (ir/control.hpp)
    std::optional<ir::TransferFunction> read_transfer_function(const Field& field, RationalUse use = RationalUse::amplifier);
    std::optional<ir::TransferFunction> read_transfer_function(const ExpressionText& text, const std::string& key,
                                                               const SourceLocation& where, RationalUse use);
    void read_electrical(const Fields& top, const SourceLocation& root_where);
    std::optional<std::vector<ex>> read_per_dof(const Field& field, const std::string& what);
    bool check_all_positive(const Field& field, const std::vector<ex>& values, const std::string& owner,
                            const std::string& unit);
    std::optional<ir::Sensor> read_sensor(const Field& field);
    std::optional<ir::TransferFunction> read_pid(const Field& field);
    std::optional<Law> read_law(const Field& field);
    const Field* single_law(const Fields& fields, const std::vector<std::string>& allowed, const std::string& owner,
                            const SourceLocation& where);
    std::optional<ir::Controller> read_controller(const Field& field);
    NameScope constant_scope_with_variable(RationalUse use);
    bool read_distribution(const Field& field, ir::Controller& c);
    bool read_control(const Fields& top, ir::Electrical& electrical);

    // ---- geometry.cpp: the cross-section for `ambc fem` (ir/geometry.hpp)
    void read_geometry(const Field& field);
};

}  // namespace ambc::spec::detail
