#include "emit/targets/dynamics_emitter.hpp"

#include <fmt/format.h>

#include <cmath>

#include "ambc_version.hpp"
#include "emit/codegen/cxx_codegen.hpp"
#include "emit/codegen/cxx_literals.hpp"
#include "emit/report/json_values.hpp"
#include "emit/codegen/template_renderer.hpp"
#include "emit/codegen/text_escape.hpp"
#include "solve/nominal.hpp"

namespace ambc::emit {

namespace {

using json = nlohmann::ordered_json;
using kainjow::mustache::data;
using cd = std::complex<double>;
constexpr double pi = 3.14159265358979323846;


// A state-space matrix: braced_matrix, and {} for a model without states.
std::string braced(const Eigen::MatrixXd& m, const std::string& indent) { return m.rows() == 0 ? "{}" : braced_matrix(m, indent); }

std::string pole_text(const std::vector<cd>& poles) {
    std::string s;
    for (const auto& p : poles) {
        if (!s.empty()) s += ", ";
        s += p.imag() == 0.0 ? fmt::format("{:.6g}", p.real())
                             : fmt::format("{:.6g}{}{:.6g}j", p.real(), p.imag() < 0 ? "-" : "+", std::abs(p.imag()));
    }
    return s;
}

std::string comment_wrapped(const std::string& label, const std::vector<std::string>& items) {
    std::string s = "// " + label + ":";
    std::size_t width = s.size();
    for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string item = " " + items[i] + (i + 1 < items.size() ? "," : "");
        if (width + item.size() > 100) {
            s += "\n//  ";
            width = 4;
        }
        s += item;
        width += item.size();
    }
    return s + "\n";
}

std::string model_block(const std::string& ns, const std::string& what, const solve::StateSpace& m,
                        const std::vector<cd>& poles, const std::optional<solve::DiscreteStateSpace>& discrete) {
    std::string s = "// " + what + ": dx/dt = A x + B u, y = C x + D u.\n";
    s += comment_wrapped("States", m.states);
    s += comment_wrapped("Inputs u", m.inputs);
    s += comment_wrapped("Outputs y", m.outputs);
    s += "// Poles [1/s]: " + pole_text(poles) + "\n";
    s += "namespace " + ns + " {\n\n";
    s += fmt::format("inline constexpr std::size_t state_count = {};\n", m.A.rows());
    s += fmt::format("inline constexpr std::size_t input_count = {};\n", m.B.cols());
    s += fmt::format("inline constexpr std::size_t output_count = {};\n\n", m.C.rows());
    auto matrices = [&](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                        const Eigen::MatrixXd& D) {
        std::string t;
        t += "template <typename T = double>\ninline constexpr ambc::Matrix<T, state_count, state_count> A = " + braced(A, "") + ";\n";
        t += "template <typename T = double>\ninline constexpr ambc::Matrix<T, state_count, input_count> B = " + braced(B, "") + ";\n";
        t += "template <typename T = double>\ninline constexpr ambc::Matrix<T, output_count, state_count> C = " + braced(C, "") + ";\n";
        t += "template <typename T = double>\ninline constexpr ambc::Matrix<T, output_count, input_count> D = " + braced(D, "") + ";\n";
        return t;
    };
    s += "// The state x, the inputs u and the outputs y, in the orders listed above.\n";
    s += "template <typename T = double>\nusing State = ambc::Vector<T, state_count>;\n";
    s += "template <typename T = double>\nusing Input = ambc::Vector<T, input_count>;\n";
    s += "template <typename T = double>\nusing Output = ambc::Vector<T, output_count>;\n\n";
    s += matrices(m.A, m.B, m.C, m.D);
    if (discrete) {
        s += "\n// Zero-order hold: x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k].\nnamespace discrete {\n\n";
        s += "template <typename T = double>\ninline constexpr T sample_time = " + scalar_literal(discrete->sample_time) + ";  // [s]\n";
        s += matrices(discrete->A, discrete->B, discrete->C, discrete->D);
        s += "\n// One sample: returns y[k] for the state x = x[k] and the inputs u = u[k] held over the\n"
             "// sample, and advances x to x[k+1]. Start from State<T>{} (the operating point).\n"
             "template <typename T>\nconstexpr Output<T> step(State<T>& x, const Input<T>& u) noexcept {\n"
             "    return ambc::state_space_step(A<T>, B<T>, C<T>, D<T>, x, u);\n}\n"
             "// The outputs y[k] alone (x unchanged): to read the position before choosing u[k].\n"
             "template <typename T>\nconstexpr Output<T> output(const State<T>& x, const Input<T>& u) noexcept {\n"
             "    return ambc::state_space_output(C<T>, D<T>, x, u);\n}\n";
        s += "\n}  // namespace discrete\n";
    }
    s += "\n}  // namespace " + ns + "\n\n";
    return s;
}


std::string vector_braced(const std::vector<double>& v) {
    std::string s = "{{";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + scalar_literal(v[i]);
    return s + "}}";
}

std::string poles_braced(const std::vector<cd>& poles) {
    if (poles.empty()) return "{}";
    std::string s = "{{\n";
    for (std::size_t i = 0; i < poles.size(); ++i)
        s += "    {{" + cxx_literal(poles[i].real()) + ", " + cxx_literal(poles[i].imag()) + "}}" + (i + 1 < poles.size() ? ",\n" : "\n");
    return s + "}}";
}

std::string domain_text(const solve::ClosedLoopModel& m) {
    return m.discrete ? fmt::format("sampled at {:g} Hz", 1.0 / m.sample_time) : std::string("continuous");
}

std::string law_text(const ir::Controller& c, const std::vector<std::string>& dofs) {
    std::string s;
    const char* v = c.domain == ir::ControllerDomain::discrete ? "z" : "s";
    if (c.form == "matrix") {
        for (std::size_t r = 0; r < c.matrix.size(); ++r)
            for (std::size_t k = 0; k < c.matrix[r].size(); ++k)
                if (!(c.matrix[r][k].numerator.size() == 1 && c.matrix[r][k].numerator[0].is_zero()))
                    s += fmt::format("//   u{} += C({}) e_{}, C({}) = {}\n", r + 1, v, dofs[k], v, c.matrix[r][k].source_text);
    } else {
        for (std::size_t k = 0; k < c.matrix.size(); ++k)
            s += fmt::format("//   u_{0} = C({2}) e_{0}, C({2}) = {1}\n", dofs[k], c.matrix[k][k].source_text, v);
    }
    return s;
}

// The controller as firmware runs it and the closed loop's poles (solve/dynamics/closed_loop.hpp).
std::string control_block(const model::MagneticModel& model, const solve::ElectricalStage& stage) {
    const auto& a = *stage.closed_loop;
    const auto& c = *model.actuator.electrical->controller;
    std::vector<std::string> dofs;
    for (const auto& d : model.actuator.dofs) dofs.push_back(d.name);
    std::string s;
    s += "// Closed loop (spec `sensor` and `controller`): y = S(s) q [V], e = -y, u = C e, V_ref = distribution u.\n";
    s += law_text(c, dofs);
    for (const auto* m : {&a.band_limited, &a.static_stiffness, a.sampled ? &*a.sampled : nullptr}) {
        if (m == nullptr) continue;
        s += fmt::format("// {}, {}: {}\n", m->stiffness, domain_text(*m), m->statement);
    }
    if (a.controller_discrete) {
        const auto& d = *a.controller_discrete;
        s += "namespace controller {\n\n";
        s += fmt::format("inline constexpr std::size_t state_count = {};\n", d.A.rows());
        s += fmt::format("inline constexpr std::size_t command_count = {};\n", d.C.rows());
        s += "// Commands u, in order: ";
        for (std::size_t i = 0; i < a.commands.size(); ++i) s += (i ? ", " : "") + a.commands[i];
        s += "\n";
        s += "template <typename T = double>\nusing State = ambc::Vector<T, state_count>;\n";
        s += "template <typename T = double>\nusing Error = ambc::Vector<T, dof_count>;  // e = -sensor output [V], per dof\n";
        s += "template <typename T = double>\nusing Commands = ambc::Vector<T, command_count>;  // u [V]\n";
        s += "template <typename T = double>\nusing AmplifierCommands = ambc::Vector<T, circuit_count>;  // V_ref [V], per circuit\n\n";
        s += "// Sensor gain of each dof [V/m, V/rad].\ntemplate <typename T = double>\ninline constexpr ambc::Vector<T, dof_count> sensor_gain = " +
             vector_braced(a.sensor_gain) + ";\n";
        s += std::string("// V_ref = distribution u") +
             (a.default_distribution ? " (default: the pseudo-inverse of Ki, each column scaled to a largest entry of 1)" : " (spec)") +
             ".\ntemplate <typename T = double>\ninline constexpr ambc::Matrix<T, circuit_count, command_count> distribution = " +
             braced(a.distribution, "") + ";\n\n";
        s += std::string(a.discrete_controller ? "// The spec's law in z" : "// The continuous law by Tustin (bilinear, no prewarping)") +
             ": x[k+1] = A x[k] + B e[k], u[k] = C x[k] + D e[k].\n";
        s += "template <typename T = double>\ninline constexpr T sample_time = " + scalar_literal(d.sample_time) + ";  // [s]\n";
        s += "template <typename T = double>\ninline constexpr ambc::Matrix<T, state_count, state_count> A = " + braced(d.A, "") + ";\n";
        s += "template <typename T = double>\ninline constexpr ambc::Matrix<T, state_count, dof_count> B = " + braced(d.B, "") + ";\n";
        s += "template <typename T = double>\ninline constexpr ambc::Matrix<T, command_count, state_count> C = " + braced(d.C, "") + ";\n";
        s += "template <typename T = double>\ninline constexpr ambc::Matrix<T, command_count, dof_count> D = " + braced(d.D, "") + ";\n\n";
        s += "// One sample: the commands u[k] for the error e[k] (the reference minus the sensor output);\n"
             "// advances x. Start from State<T>{}.\n"
             "template <typename T>\nconstexpr Commands<T> step(State<T>& x, const Error<T>& e) noexcept {\n"
             "    return ambc::state_space_step(A<T>, B<T>, C<T>, D<T>, x, e);\n}\n\n";
        s += "// The amplifiers' commands V_ref = distribution u.\n"
             "template <typename T>\nconstexpr AmplifierCommands<T> amplifier_commands(const Commands<T>& u) noexcept {\n"
             "    return ambc::multiply(distribution<T>, u);\n}\n\n";
        s += "}  // namespace controller\n\n";
    }
    s += "// Closed-loop poles [1/s] as {re, im}; a sampled loop's as ln(z)/T.\nnamespace closed_loop {\n\n";
    auto poles_of = [&](const std::string& name, const solve::ClosedLoopModel& m, const std::string& what) {
        std::string t = "// " + what + " (" + domain_text(m) + ").\n";
        t += fmt::format("inline constexpr bool {}_stable = {};\n", name, m.stable ? "true" : "false");
        t += fmt::format("inline constexpr std::array<std::array<double, 2>, {}> {}_poles = {};\n", m.poles.size(), name,
                         poles_braced(m.poles));
        return t;
    };
    s += poles_of("band_limited", a.band_limited, "The model as derived: back-EMF included, the stiffness K_x G_x(s)");
    s += poles_of("static_stiffness", a.static_stiffness, "Without the back-EMF: the static K_x of the usual model");
    if (a.sampled) s += poles_of("sampled", *a.sampled, "As firmware runs it: the controller above, plant by zero-order hold");
    s += "\n}  // namespace closed_loop\n\n";
    return s;
}

std::string m_matrix(const Eigen::MatrixXd& m) {
    if (m.rows() == 0 || m.cols() == 0) return fmt::format("zeros({}, {})", m.rows(), m.cols());
    std::string s = "[";
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        if (r) s += ";\n   ";
        for (Eigen::Index c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + cxx_literal(m(r, c));
    }
    return s + "]";
}

std::string m_strings(const std::vector<std::string>& v) {
    std::string s = "{";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", '" : "'") + v[i] + "'";
    return s + "}";
}

std::string m_model(const std::string& name, const solve::StateSpace& m, const std::optional<solve::DiscreteStateSpace>& d) {
    std::string s;
    s += name + ".A = " + m_matrix(m.A) + ";\n";
    s += name + ".B = " + m_matrix(m.B) + ";\n";
    s += name + ".C = " + m_matrix(m.C) + ";\n";
    s += name + ".D = " + m_matrix(m.D) + ";\n";
    s += name + ".states = " + m_strings(m.states) + ";\n";
    s += name + ".inputs = " + m_strings(m.inputs) + ";\n";
    s += name + ".outputs = " + m_strings(m.outputs) + ";\n";
    if (d) {
        s += name + ".discrete.Ts = " + cxx_literal(d->sample_time) + ";\n";
        s += name + ".discrete.A = " + m_matrix(d->A) + ";\n";
        s += name + ".discrete.B = " + m_matrix(d->B) + ";\n";
        s += name + ".discrete.C = " + m_matrix(d->C) + ";\n";
        s += name + ".discrete.D = " + m_matrix(d->D) + ";\n";
    }
    return s;
}

std::string m_column(const std::vector<double>& v) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size()), 1);
    for (std::size_t i = 0; i < v.size(); ++i) m(static_cast<Eigen::Index>(i), 0) = std::isfinite(v[i]) ? v[i] : 0.0;
    return m_matrix(m);
}

std::string m_poles(const std::vector<cd>& poles) {
    if (poles.empty()) return "zeros(0, 1)";
    std::string s = "[";
    for (std::size_t i = 0; i < poles.size(); ++i)
        s += (i ? ";\n   " : "") + cxx_literal(poles[i].real()) + (std::signbit(poles[i].imag()) ? " - " : " + ") +
             cxx_literal(std::abs(poles[i].imag())) + "i";
    return s + "]";
}

// The closed loop's parts (to rebuild it) and its state matrices per model.
std::string m_closed_loop(const solve::ClosedLoopAnalysis& a) {
    std::string s;
    std::vector<double> bandwidth = a.sensor_bandwidth_hz;
    s += "m.closed_loop.sensor.gain = " + m_column(a.sensor_gain) + ";\n";
    s += "m.closed_loop.sensor.bandwidth_hz = " + m_column(bandwidth) + ";  % 0: no lag\n";
    s += "m.closed_loop.distribution = " + m_matrix(a.distribution) + ";\n";
    s += "m.closed_loop.commands = " + m_strings(a.commands) + ";\n";
    if (!a.discrete_controller) {
        s += "m.closed_loop.controller.A = " + m_matrix(a.controller.A) + ";\n";
        s += "m.closed_loop.controller.B = " + m_matrix(a.controller.B) + ";\n";
        s += "m.closed_loop.controller.C = " + m_matrix(a.controller.C) + ";\n";
        s += "m.closed_loop.controller.D = " + m_matrix(a.controller.D) + ";\n";
    }
    if (a.controller_discrete) {
        const auto& d = *a.controller_discrete;
        s += "m.closed_loop.controller.discrete.Ts = " + cxx_literal(d.sample_time) + ";\n";
        s += "m.closed_loop.controller.discrete.A = " + m_matrix(d.A) + ";\n";
        s += "m.closed_loop.controller.discrete.B = " + m_matrix(d.B) + ";\n";
        s += "m.closed_loop.controller.discrete.C = " + m_matrix(d.C) + ";\n";
        s += "m.closed_loop.controller.discrete.D = " + m_matrix(d.D) + ";\n";
    }
    auto model = [&](const std::string& name, const solve::ClosedLoopModel& c) {
        std::string t;
        t += "m.closed_loop." + name + ".A = " + m_matrix(c.closed.A) + ";\n";
        t += "m.closed_loop." + name + ".poles = " + m_poles(c.discrete ? c.z_poles : c.poles) + ";" +
             (c.discrete ? "  % in z" : "") + "\n";
        t += std::string("m.closed_loop.") + name + ".stable = " + (c.stable ? "true" : "false") + ";\n";
        return t;
    };
    s += model("band_limited", a.band_limited);
    s += model("static_stiffness", a.static_stiffness);
    if (a.sampled) s += model("sampled", *a.sampled);
    return s;
}

json poles_json(const std::vector<cd>& poles) {
    json out = json::array();
    for (const auto& p : poles) out.push_back({p.real(), p.imag()});
    return out;
}

json state_space_json(const solve::StateSpace& m, const std::optional<solve::DiscreteStateSpace>& d) {
    json j;
    j["states"] = m.states;
    j["inputs"] = m.inputs;
    j["outputs"] = m.outputs;
    j["A"] = matrix_rows(m.A);
    j["B"] = matrix_rows(m.B);
    j["C"] = matrix_rows(m.C);
    j["D"] = matrix_rows(m.D);
    if (d) j["discrete"] = {{"sample_time", d->sample_time}, {"A", matrix_rows(d->A)}, {"B", matrix_rows(d->B)}, {"C", matrix_rows(d->C)}, {"D", matrix_rows(d->D)}};
    return j;
}

json rational_json(const ir::TransferFunction& tf) {
    const auto r = solve::to_rational(tf);
    return {{"text", tf.source_text}, {"numerator_ascending", r.numerator}, {"denominator_ascending", r.denominator}};
}

// Bode data of the actuator model: I and F per V_ref, and F per q with the
// back-EMF (dq/dt = s q) included: the dynamic stiffness −(Kx + ...).
json bode_json(const model::MagneticModel& model, const solve::ElectricalStage& stage) {
    const auto response = solve::actuator_frequency_response(stage.dynamics, stage.numbers.L.rows(),
                                                             static_cast<Eigen::Index>(model.dof_count));
    json out;
    out["frequency_hz"] = response.frequency_hz;
    // Units: F_<dof> in N (N m for a rotation), I in A; V_ref in V, a dof in m (rad).
    auto unit_of = [&](const std::string& name, bool output) {
        if (name.rfind("Vref", 0) == 0) return std::string("V");
        if (output && name.rfind("I", 0) == 0) return std::string("A");
        for (const auto& dof : model.actuator.dofs) {
            const bool rotation = dof.kind == ir::DofKind::rotation;
            if (output && name == "F_" + dof.name) return std::string(rotation ? "N m" : "N");
            if (!output && name == dof.name) return std::string(rotation ? "rad" : "m");
        }
        return std::string("?");
    };
    json responses = json::array();
    for (const auto& ser : response.series)
        responses.push_back({{"output", ser.output},
                             {"input", ser.input},
                             {"unit", unit_of(ser.output, true) + "/" + unit_of(ser.input, false)},
                             {"magnitude", ser.magnitude},
                             {"phase_deg", ser.phase_deg}});
    out["responses"] = responses;
    return out;
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json decibels(double linear) { return std::isfinite(linear) && linear > 0 ? json(20 * std::log10(linear)) : json(nullptr); }

json closed_loop_model_json(const solve::ClosedLoopModel& m) {
    json j;
    j["stiffness"] = m.stiffness;
    j["domain"] = m.discrete ? "sampled" : "continuous";
    if (m.discrete) j["sample_time"] = m.sample_time;
    j["stable"] = m.stable;
    j["statement"] = m.statement;
    j["state_count"] = m.closed.A.rows();
    j["poles"] = poles_json(m.poles);
    if (m.discrete) j["z_poles"] = poles_json(m.z_poles);
    json damping = json::array(), frequency = json::array();
    for (std::size_t i = 0; i < m.poles.size(); ++i) {
        damping.push_back(finite_or_null(m.damping[i]));
        frequency.push_back(m.natural_frequency_hz[i]);
    }
    j["damping"] = damping;
    j["natural_frequency_hz"] = frequency;
    json loops = json::array();
    for (const auto& b : m.loops) {
        json l;
        l["break"] = b.name;
        l["gain_margin"] = {{"upper", finite_or_null(b.gain_margin_upper)},
                            {"upper_db", decibels(b.gain_margin_upper)},
                            {"upper_hz", finite_or_null(b.gain_margin_upper_hz)},
                            {"lower", b.gain_margin_lower},
                            {"lower_db", decibels(b.gain_margin_lower)},
                            {"lower_hz", finite_or_null(b.gain_margin_lower_hz)}};
        l["phase_margin_deg"] = finite_or_null(b.phase_margin_deg);
        l["phase_margin_hz"] = finite_or_null(b.phase_margin_hz);
        l["sensitivity_peak"] = b.sensitivity_peak;
        l["sensitivity_peak_db"] = decibels(b.sensitivity_peak);
        l["sensitivity_peak_hz"] = b.sensitivity_peak_hz;
        l["iso_14839_3_zone"] = b.iso_zone;
        json magnitude = json::array(), phase = json::array();
        double previous = 0;
        for (std::size_t i = 0; i < b.loop_gain.size(); ++i) {
            magnitude.push_back(std::abs(b.loop_gain[i]));
            double ph = std::arg(b.loop_gain[i]) * 180 / pi;
            if (i > 0) {  // unwrapped along frequency
                while (ph - previous > 180) ph -= 360;
                while (ph - previous < -180) ph += 360;
            }
            previous = ph;
            phase.push_back(ph);
        }
        l["curves"] = {{"frequency_hz", b.frequency_hz},
                       {"sensitivity", b.sensitivity},
                       {"loop_gain_magnitude", magnitude},
                       {"loop_gain_phase_deg", phase}};
        loops.push_back(l);
    }
    j["loops"] = loops;
    return j;
}

json closed_loop_json(const model::MagneticModel& model, const solve::ClosedLoopAnalysis& a) {
    const auto& c = *model.actuator.electrical->controller;
    json j;
    json bandwidth = json::array();
    for (double b : a.sensor_bandwidth_hz) bandwidth.push_back(finite_or_null(b));
    j["sensor"] = {{"gain", a.sensor_gain}, {"bandwidth_hz", bandwidth}};
    json laws = json::array();
    for (const auto& row : c.matrix) {
        json r = json::array();
        for (const auto& tf : row) r.push_back(rational_json(tf));
        laws.push_back(r);
    }
    json controller;
    controller["form"] = c.form;
    controller["domain"] = a.discrete_controller ? "z" : "s";
    controller["commands"] = a.commands;
    controller["laws"] = laws;
    if (a.controller_discrete) {
        const auto& d = *a.controller_discrete;
        controller["discrete"] = {{"method", a.discrete_controller ? "the spec's law in z" : "Tustin (bilinear), no prewarping"},
                                  {"sample_time", d.sample_time},
                                  {"A", matrix_rows(d.A)},
                                  {"B", matrix_rows(d.B)},
                                  {"C", matrix_rows(d.C)},
                                  {"D", matrix_rows(d.D)}};
    }
    j["controller"] = controller;
    j["distribution"] = {{"rule", a.default_distribution ? "default: the pseudo-inverse of Ki, each column scaled to a largest entry of 1"
                                                         : "spec"},
                         {"circuits_by_commands", matrix_rows(a.distribution)}};
    j["iso_14839_3"] = {{"zone_limits", {{"A_B", solve::Iso14839Zones::a_b}, {"B_C", solve::Iso14839Zones::b_c}, {"C_D", solve::Iso14839Zones::c_d}}},
                        {"quantity", "peak of |S| = |1/(1 + L)| at each loop break"}};
    json models = json::array();
    models.push_back(closed_loop_model_json(a.band_limited));
    models.push_back(closed_loop_model_json(a.static_stiffness));
    if (a.sampled) models.push_back(closed_loop_model_json(*a.sampled));
    j["models"] = models;
    return j;
}

std::string margin_text(double gain, double hz, bool upper) {
    if (upper ? !std::isfinite(gain) : gain <= 0.0) return upper ? "none (no gain increase destabilises)" : "none (stable down to zero gain)";
    return fmt::format("x{:.4g} ({:+.2f} dB) at {:.4g} Hz", gain, 20 * std::log10(gain), hz);
}

std::string closed_loop_text(const model::MagneticModel& model, const solve::ClosedLoopAnalysis& a) {
    const auto& c = *model.actuator.electrical->controller;
    std::vector<std::string> dofs;
    for (const auto& d : model.actuator.dofs) dofs.push_back(d.name);
    std::string s = "\nClosed loop: y = S(s) q, e = -y, u = C e, V_ref = T u\n";
    for (std::size_t k = 0; k < a.sensor_gain.size(); ++k)
        s += fmt::format("  sensor {}: {:g} V/m{}\n", dofs[k], a.sensor_gain[k],
                         std::isfinite(a.sensor_bandwidth_hz[k]) ? fmt::format(", first-order lag at {:g} Hz", a.sensor_bandwidth_hz[k])
                                                                  : std::string());
    std::string laws = law_text(c, dofs);
    for (std::size_t at = laws.find("//"); at != std::string::npos; at = laws.find("//", at)) laws.replace(at, 2, " ");
    s += "  controller (" + std::string(a.discrete_controller ? "z" : "s") + "):\n" + laws;
    s += std::string("  distribution T [circuits x commands]") + (a.default_distribution ? " (default: pinv(Ki), columns scaled to 1)" : "") + ":\n";
    for (Eigen::Index r = 0; r < a.distribution.rows(); ++r) {
        s += "  ";
        for (Eigen::Index k = 0; k < a.distribution.cols(); ++k) s += fmt::format("{:>12.6g}", a.distribution(r, k));
        s += "\n";
    }
    for (const auto* m : {&a.band_limited, &a.static_stiffness, a.sampled ? &*a.sampled : nullptr}) {
        if (m == nullptr) continue;
        s += fmt::format("  {} ({}): {}\n", m->stiffness, domain_text(*m), m->statement);
        s += "    poles [1/s]          damping   f_n [Hz]\n";
        for (std::size_t i = 0; i < m->poles.size(); ++i) {
            if (m->poles[i].imag() < 0) continue;
            const std::string p = m->poles[i].imag() == 0.0 ? fmt::format("{:.5g}", m->poles[i].real())
                                                             : fmt::format("{:.5g} +-{:.5g}j", m->poles[i].real(), m->poles[i].imag());
            s += fmt::format("    {:<20} {:>8.4g} {:>10.4g}\n", p, m->damping[i], m->natural_frequency_hz[i]);
        }
        for (const auto& b : m->loops)
            s += fmt::format("    break at {}: gain margin up {}, down {}; phase margin {}; peak sensitivity {:.3g} ({:.1f} dB) at "
                             "{:.4g} Hz: ISO 14839-3 zone {}\n",
                             b.name, margin_text(b.gain_margin_upper, b.gain_margin_upper_hz, true),
                             margin_text(b.gain_margin_lower, b.gain_margin_lower_hz, false),
                             std::isfinite(b.phase_margin_deg) ? fmt::format("{:.1f} deg at {:.4g} Hz", b.phase_margin_deg, b.phase_margin_hz)
                                                               : std::string("none (|L| never crosses 1)"),
                             b.sensitivity_peak, 20 * std::log10(b.sensitivity_peak), b.sensitivity_peak_hz, b.iso_zone);
    }
    s += fmt::format("  ISO 14839-3 zones by peak sensitivity: A < {:g}, B < {:g}, C < {:g}, D above\n", solve::Iso14839Zones::a_b,
                     solve::Iso14839Zones::b_c, solve::Iso14839Zones::c_d);
    return s;
}

}  // namespace

std::vector<GeneratedFile> emit_dynamics(const model::MagneticModel& model, const solve::ElectricalStage& stage) {
    const auto& a = model.actuator;
    const auto& el = *a.electrical;
    const auto& e = stage.numbers;
    const auto& d = stage.dynamics;
    TemplateContext context;
    context.set("name", a.name);
    context.set("title", a.title.empty() ? std::string("actuator model") : a.title);
    context.set("version", std::string(ambc::version));
    context.set("spec", text::shown_file_name(a.spec_basename));
    context.set("voltage_gain", el.amplifier.voltage_gain.source_text);
    context.set("current_gain", el.amplifier.current_gain.source_text);
    context.set("sense_resistance", fmt::format("{:g}", d.sense_resistance));
    context.set("circuit_count", std::to_string(e.L.rows()));
    std::string lines;
    for (std::size_t c = 0; c < stage.model.circuit_sets.size(); ++c) {
        std::string members;
        const auto coil = static_cast<std::size_t>(stage.model.circuit_sets[c]);
        for (const auto& mem : a.coils.sets[coil].members)
            members += fmt::format(" {}{}", mem.sign < 0 ? "-" : "+", mem.pole + 1);
        lines += fmt::format("//   {}: coil {}, poles{}  bias {:g} A  R {:g} ohm\n", c + 1, coil + 1, members,
                             e.bias(static_cast<Eigen::Index>(c)), e.R(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c)));
    }
    if (!lines.empty()) lines.pop_back();
    context.set("circuit_lines", lines);
    std::string note;
    if (d.algebraic_modes == 0) {
        note = "L is regular: the circuit currents are states.";
    } else {
        note = fmt::format(
            "L is singular ({} zero-inductance mode{}, power paper eq 30): those modes are no states; their\n"
            "// current follows the voltage at once through R + R0 G_I(inf) (feedthrough in D). The current\n"
            "// states are the modal currents of L's range (L's eigenvectors; outputs I are circuit currents).",
            d.algebraic_modes, d.algebraic_modes == 1 ? "" : "s");
        if (e.ring_applicable)
            note += fmt::format("\n// A decoupling ring of l_p = {:.6g} H per circuit (power paper eq 33) would {}.", e.ring_inductance,
                                e.ring_decouples ? "make L diagonal (eq 34)" : "give the null mode inductance");
    }
    context.set("inductance_note", note);
    context.set("eddy_note",
                d.eddy ? fmt::format("Eddy currents (eq 24-27): flux, linkage and force lag their static values by\n"
                                     "// 1/(1 + c' sqrt(s)), c' = {:.6g} s^(1/2), sqrt(s) approximated by {} pole/zero pairs\n"
                                     "// (relative error of the lag at most {:.3g} over {:g} to {:g} Hz): the \"eddy lag\" states.",
                                     d.eddy->coefficient, d.eddy->order, d.eddy->max_relative_error, d.eddy->band_low_hz,
                                     d.eddy->band_high_hz)
                       : std::string("No eddy currents in the spec: flux follows current and position at once."));
    context.set("bias", braced(e.bias, ""));
    context.set("L", braced(e.L, ""));
    context.set("R", braced(e.R, ""));
    context.set("E", braced(e.E, ""));
    context.set("Ki", braced(e.Ki, ""));
    context.set("Kx", braced(e.Kx, ""));
    std::string models = model_block("actuator", "Amplifiers and coils", d.actuator, d.actuator_poles, d.actuator_discrete);
    if (d.plant) models += model_block("plant", "Amplifiers, coils and the rotor's mass/inertia", *d.plant, d.plant_poles, d.plant_discrete);
    if (stage.closed_loop) models += control_block(model, stage);
    if (!models.empty()) models.pop_back();
    context.set("models", models);

    std::string body;
    body += "m.bias_currents = " + m_matrix(e.bias) + ";\n";
    body += "m.L = " + m_matrix(e.L) + ";\n";
    body += "m.R = " + m_matrix(e.R) + ";\n";
    body += "m.E = " + m_matrix(e.E) + ";\n";
    body += "m.Ki = " + m_matrix(e.Ki) + ";\n";
    body += "m.Kx = " + m_matrix(e.Kx) + ";\n";
    body += m_model("m.actuator", d.actuator, d.actuator_discrete);
    if (d.plant) body += m_model("m.plant", *d.plant, d.plant_discrete);
    if (stage.closed_loop) body += m_closed_loop(*stage.closed_loop);
    body.pop_back();
    TemplateContext m_context;
    m_context.set("name", a.name);
    m_context.set("title", a.title.empty() ? std::string("actuator model") : a.title);
    m_context.set("version", std::string(ambc::version));
    m_context.set("spec", text::shown_file_name(a.spec_basename));
    m_context.set("body", body);

    return {{a.name + "/" + a.name + "_dynamics.hpp", render_template("dynamics.hpp.mustache", context)},
            {a.name + "/" + a.name + "_dynamics.m", render_template("dynamics.m.mustache", m_context)}};
}

std::string dynamics_text(const model::MagneticModel& model, const solve::ElectricalStage& stage) {
    const auto& e = stage.numbers;
    const auto& d = stage.dynamics;
    auto matrix = [](const Eigen::MatrixXd& m) {
        std::string s;
        for (Eigen::Index r = 0; r < m.rows(); ++r) {
            s += "  ";
            for (Eigen::Index c = 0; c < m.cols(); ++c) s += fmt::format("{:>14.6g}", m(r, c));
            s += "\n";
        }
        return s;
    };
    std::string s = "\nElectrical model at the operating point (circuit bias currents [A]):\n" + matrix(e.bias.transpose());
    s += "Ki = dF/dI per circuit (eq 36-37) [N/A]:\n" + matrix(e.Ki);
    s += "Kx = -dF/dq (F = Ki i - Kx q) [N/m]:\n" + matrix(e.Kx);
    s += "L, inductance of the circuits [H]:\n" + matrix(e.L);
    s += "  eigenvalues:" + [&] {
        std::string t;
        for (Eigen::Index i = 0; i < e.inductance_eigenvalues.size(); ++i) t += fmt::format(" {:.6g}", e.inductance_eigenvalues(i));
        return t;
    }() + "\n";
    if (e.null_space.cols() > 0) {
        s += fmt::format("  {} zero-inductance mode(s) (a pure resistance to a switching amplifier), basis:\n",
                         e.null_space.cols()) +
             matrix(e.null_space.transpose());
        if (e.ring_applicable)
            s += fmt::format("  decoupling ring (power paper eq 33): l_p = {:.6g} H per circuit{}\n", e.ring_inductance,
                             e.ring_decouples ? ", which makes L diagonal (eq 34)" : "");
    }
    s += "E = dλ/dq, back-EMF per unit velocity [V s/m]:\n" + matrix(e.E);
    s += "Poles of amplifiers + coils [1/s]: " + pole_text(d.actuator_poles) + "\n";
    if (d.plant) s += "Poles with the rotor [1/s]: " + pole_text(d.plant_poles) + "\n";
    for (std::size_t k = 0; k < d.voltage_limit_hz.size(); ++k)
        s += fmt::format("Back-EMF of a {:g} motion of {} reaches the bus voltage above {:.4g} Hz\n",
                         d.voltage_limit_amplitude[k], model.actuator.dofs[k].name, d.voltage_limit_hz[k]);
    if (d.eddy)
        s += fmt::format("Eddy-current lag 1/(1 + {:.6g} sqrt(s)): {} pole/zero pairs, relative error <= {:.3g} over {:g}-{:g} Hz\n",
                         d.eddy->coefficient, d.eddy->order, d.eddy->max_relative_error, d.eddy->band_low_hz,
                         d.eddy->band_high_hz);
    if (stage.closed_loop) s += closed_loop_text(model, *stage.closed_loop);
    return s;
}

void add_dynamics_json(json& report, const model::MagneticModel& model, const solve::ElectricalStage& stage) {
    const auto& el = *model.actuator.electrical;
    const auto& e = stage.numbers;
    const auto& d = stage.dynamics;
    json circuits = json::array();
    for (std::size_t c = 0; c < stage.model.circuit_sets.size(); ++c) circuits.push_back(stage.model.circuit_sets[c] + 1);
    report["circuit_coil_sets"] = circuits;
    report["bias_currents"] = vector_values(e.bias);
    report["Ki"] = matrix_rows(e.Ki_independent);
    report["Ki_circuits"] = matrix_rows(e.Ki);
    report["Kx"] = matrix_rows(e.Kx);
    report["L"] = matrix_rows(e.L);
    report["L_eigenvalues"] = vector_values(e.inductance_eigenvalues);
    report["L_null_space"] = matrix_rows(e.null_space);
    if (e.ring_applicable)
        report["decoupling_ring"] = {{"windings", vector_values(e.ring_windings)},
                                     {"l_p", e.ring_inductance},
                                     {"L_with_ring", matrix_rows(e.L_with_ring)},
                                     {"diagonal", e.ring_decouples}};
    report["R_circuits"] = matrix_rows(e.R);
    report["back_emf"] = matrix_rows(e.E);
    report["amplifier"] = {{"G_V", rational_json(el.amplifier.voltage_gain)},
                           {"G_I", rational_json(el.amplifier.current_gain)},
                           {"R0", d.sense_resistance}};
    report["algebraic_current_modes"] = d.algebraic_modes;
    json state_space;
    state_space["actuator"] = state_space_json(d.actuator, d.actuator_discrete);
    if (d.plant) state_space["plant"] = state_space_json(*d.plant, d.plant_discrete);
    report["state_space"] = state_space;
    json poles;
    poles["actuator"] = poles_json(d.actuator_poles);
    if (d.plant) poles["plant"] = poles_json(d.plant_poles);
    report["system_poles"] = poles;  // "poles" is the stator's pole list
    report["bode"] = bode_json(model, stage);
    if (!d.voltage_limit_hz.empty()) {
        json limits = json::array();
        for (std::size_t k = 0; k < d.voltage_limit_hz.size(); ++k)
            limits.push_back({{"dof", model.actuator.dofs[k].name},
                              {"amplitude", d.voltage_limit_amplitude[k]},
                              {"frequency_hz", d.voltage_limit_hz[k]},
                              {"command_referred_frequency_hz", d.voltage_limit_command_referred_hz[k]}});
        report["voltage_limit"] = limits;
    }
    if (d.eddy) {
        report["eddy_currents"] = {{"coefficient", d.eddy->coefficient},
                                   {"order", d.eddy->order},
                                   {"band_hz", {d.eddy->band_low_hz, d.eddy->band_high_hz}},
                                   {"max_relative_error", d.eddy->max_relative_error},
                                   {"sqrt_s_gain", d.eddy->gain},
                                   {"sqrt_s_zeros", d.eddy->zeros},
                                   {"sqrt_s_poles", d.eddy->poles}};
    }
    if (stage.closed_loop) report["closed_loop"] = closed_loop_json(model, *stage.closed_loop);
}

}  // namespace ambc::emit
