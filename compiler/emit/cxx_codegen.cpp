#include "emit/cxx_codegen.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "emit/canonical_order.hpp"

namespace ambc::emit {

std::string cxx_literal(double value) {
    if (!std::isfinite(value)) throw std::invalid_argument("cxx_literal: value is not finite");
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    std::string text(buffer, result.ptr);
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

namespace {

// Enough that rounding the folded value to double is correct, with margin
// for the cancellation inside sums of constants.
constexpr long folding_digits = 30;

class DigitsGuard {
public:
    explicit DigitsGuard(long digits) : saved_(GiNaC::Digits) { GiNaC::Digits = digits; }
    ~DigitsGuard() { GiNaC::Digits = saved_; }
    DigitsGuard(const DigitsGuard&) = delete;
    DigitsGuard& operator=(const DigitsGuard&) = delete;

private:
    long saved_;
};

// ---------------------------------------------------------------------------
// The code graph: what the printed C++ computes, hash-consed so that equal
// subexpressions are one node.

using CodeId = std::uint32_t;
constexpr CodeId no_code = std::numeric_limits<CodeId>::max();

enum class CodeKind { literal, symbol, sum, product, power, call };
enum class PowerForm { repeated, square_root, general };

struct CodeNode {
    CodeKind kind = CodeKind::literal;
    // literal: its value; product: the coefficient; sum: the constant term.
    double number = 0.0;
    // symbol: its name; call: the C++ function.
    std::string name;
    // sum: term cores; product: numerator then denominator factors;
    // power: {base, exponent literal or expression}; call: arguments.
    std::vector<CodeId> operands;
    std::vector<double> coefficients;  // sum: one per term
    std::size_t numerator_size = 0;    // product
    PowerForm power_form = PowerForm::general;
    int repetitions = 0;  // PowerForm::repeated: base * base * ...
};

// coefficient * core, or the constant `coefficient` when core == no_code.
// Lowering returns this so that a sum's terms and a product's factors can
// absorb numeric coefficients instead of hiding them inside a node.
struct Scaled {
    double coefficient = 1.0;
    CodeId core = no_code;
};

// GiNaC functions whose <cmath> namesake takes the same arguments.
bool has_cmath_equivalent(const std::string& function) {
    static const std::set<std::string> functions{"sin",  "cos",  "tan",   "asin",  "acos",  "atan",
                                                 "atan2", "sinh", "cosh", "tanh",  "asinh", "acosh",
                                                 "atanh", "exp",  "log",  "abs"};
    return functions.count(function) > 0;
}

double real_to_double(const GiNaC::numeric& value) {
    if (!value.is_real()) {
        std::ostringstream text;
        text << GiNaC::ex(value);
        throw std::invalid_argument("cxx codegen: constant subexpression is not real: " + text.str());
    }
    return value.to_double();
}

class CodeGraph {
public:
    explicit CodeGraph(const CanonicalForm& form) : form_(form) {}

    [[nodiscard]] const CodeNode& node(CodeId id) const { return nodes_[id]; }
    [[nodiscard]] std::size_t size() const { return nodes_.size(); }

    Scaled lower(NodeId id) {
        if (auto found = lowered_.find(id); found != lowered_.end()) return found->second;
        const Scaled result = lower_uncached(id);
        lowered_.emplace(id, result);
        return result;
    }

private:
    Scaled lower_uncached(NodeId id) {
        const CanonicalNode& n = form_.node(id);
        if (!n.has_symbols) return {real_to_double(constant_value(id)), no_code};
        switch (n.kind) {
            case NodeKind::symbol: {
                CodeNode symbol;
                symbol.kind = CodeKind::symbol;
                symbol.name = n.name;
                return {1.0, make(std::move(symbol))};
            }
            case NodeKind::function: return {1.0, lower_call(n)};
            case NodeKind::power: return lower_power(id);
            case NodeKind::mul: return lower_product(n);
            case NodeKind::add: return lower_sum(n);
            case NodeKind::number:
            case NodeKind::constant: break;  // symbol-free, folded above
        }
        throw std::logic_error("cxx codegen: unexpected node kind");
    }

    CodeId lower_call(const CanonicalNode& n) {
        if (!has_cmath_equivalent(n.name)) {
            throw std::invalid_argument("cxx codegen: no C++ function for '" + n.name + "'");
        }
        CodeNode call;
        call.kind = CodeKind::call;
        call.name = "std::" + n.name;
        for (NodeId arg : n.operands) call.operands.push_back(materialize(lower(arg)));
        return make(std::move(call));
    }

    Scaled lower_power(NodeId id) {
        if (form_.is_reciprocal_power(id)) return {1.0, make_product(1.0, {}, {divisor(id)})};
        const CanonicalNode& n = form_.node(id);
        const NodeId base = n.operands[0];
        const NodeId exponent = n.operands[1];
        if (form_.node(exponent).kind == NodeKind::number && form_.number(exponent).is_real()) {
            return {1.0, positive_power(materialize(lower(base)), form_.number(exponent))};
        }
        return {1.0, make_power(materialize(lower(base)), materialize(lower(exponent)), PowerForm::general, 0)};
    }

    // For base^(-r): base^r, which divides.
    CodeId divisor(NodeId reciprocal_power) {
        const CanonicalNode& n = form_.node(reciprocal_power);
        return positive_power(materialize(lower(n.operands[0])), -form_.number(n.operands[1]));
    }

    Scaled lower_product(const CanonicalNode& n) {
        GiNaC::numeric constant_factor = 1;
        double folded_factor = 1.0;
        std::vector<CodeId> numerator;
        std::vector<CodeId> denominator;
        for (NodeId factor : n.operands) {
            if (!form_.node(factor).has_symbols) {
                constant_factor *= constant_value(factor);
            } else if (form_.is_reciprocal_power(factor)) {
                denominator.push_back(divisor(factor));
            } else {
                const Scaled lowered = lower(factor);
                folded_factor *= lowered.coefficient;
                if (lowered.core != no_code) numerator.push_back(lowered.core);
            }
        }
        const double coefficient = real_to_double(constant_factor) * folded_factor;
        if (coefficient == 0.0) return {0.0, no_code};
        if (numerator.size() == 1 && denominator.empty()) return {coefficient, numerator.front()};
        if (numerator.empty() && denominator.empty()) return {coefficient, no_code};
        return {coefficient, make_product(1.0, std::move(numerator), std::move(denominator))};
    }

    Scaled lower_sum(const CanonicalNode& n) {
        GiNaC::numeric constant_terms = 0;
        double folded_terms = 0.0;
        std::vector<double> coefficients;
        std::vector<CodeId> cores;
        for (NodeId term : n.operands) {
            if (!form_.node(term).has_symbols) {
                constant_terms += constant_value(term);
                continue;
            }
            const Scaled lowered = lower(term);
            if (lowered.coefficient == 0.0) continue;
            if (lowered.core == no_code) {
                folded_terms += lowered.coefficient;
                continue;
            }
            coefficients.push_back(lowered.coefficient);
            cores.push_back(lowered.core);
        }
        const double constant = real_to_double(constant_terms) + folded_terms;
        if (cores.empty()) return {constant, no_code};
        if (cores.size() == 1 && constant == 0.0) return {coefficients.front(), cores.front()};
        CodeNode sum;
        sum.kind = CodeKind::sum;
        sum.number = constant;
        sum.operands = std::move(cores);
        sum.coefficients = std::move(coefficients);
        return {1.0, make(std::move(sum))};
    }

    // The value of a symbol-free node, evaluated operand by operand in
    // canonical order: GiNaC's own evalf would round in its internal order.
    GiNaC::numeric constant_value(NodeId id) {
        if (auto found = constants_.find(id); found != constants_.end()) return found->second;
        const CanonicalNode& n = form_.node(id);
        GiNaC::numeric value;
        switch (n.kind) {
            case NodeKind::number:
            case NodeKind::constant: value = evaluated(n.leaf); break;
            case NodeKind::power: {
                // An exact rational exponent keeps (-2)^2 real: a float one goes through log().
                const NodeId exponent = n.operands[1];
                const bool exact = form_.node(exponent).kind == NodeKind::number && form_.number(exponent).is_rational();
                value = constant_value(n.operands[0]).power(exact ? form_.number(exponent) : constant_value(exponent));
                break;
            }
            case NodeKind::mul:
                value = 1;
                for (NodeId factor : n.operands) value *= constant_value(factor);
                break;
            case NodeKind::add:
                value = 0;
                for (NodeId term : n.operands) value += constant_value(term);
                break;
            case NodeKind::function: {
                GiNaC::exvector args;
                for (NodeId arg : n.operands) args.push_back(constant_value(arg));
                value = evaluated(GiNaC::function(n.function_serial, args));
                break;
            }
            case NodeKind::symbol: throw std::logic_error("cxx codegen: a symbol is not constant");
        }
        constants_.emplace(id, value);
        return value;
    }

    static GiNaC::numeric evaluated(const GiNaC::ex& e) {
        const GiNaC::ex value = e.evalf();
        if (!GiNaC::is_a<GiNaC::numeric>(value)) {
            std::ostringstream text;
            text << e;
            throw std::invalid_argument("cxx codegen: cannot evaluate constant " + text.str());
        }
        return GiNaC::ex_to<GiNaC::numeric>(value);
    }

    CodeId materialize(Scaled s) {
        if (s.core == no_code) return make_literal(s.coefficient);
        if (s.coefficient == 1.0) return s.core;
        return make_product(s.coefficient, {s.core}, {});
    }

    // base^exponent for a positive number exponent.
    CodeId positive_power(CodeId base, const GiNaC::numeric& exponent) {
        if (exponent.is_equal(1)) return base;
        if (exponent.is_integer() && exponent >= 2 && exponent <= 4) {
            return make_power(base, make_literal(real_to_double(exponent)), PowerForm::repeated, exponent.to_int());
        }
        const PowerForm form = exponent.is_equal(GiNaC::numeric(1, 2)) ? PowerForm::square_root : PowerForm::general;
        return make_power(base, make_literal(real_to_double(exponent)), form, 0);
    }

    CodeId make_literal(double value) {
        CodeNode literal;
        literal.kind = CodeKind::literal;
        literal.number = value;
        return make(std::move(literal));
    }

    CodeId make_power(CodeId base, CodeId exponent, PowerForm form, int repetitions) {
        CodeNode power;
        power.kind = CodeKind::power;
        power.operands = {base, exponent};
        power.power_form = form;
        power.repetitions = repetitions;
        return make(std::move(power));
    }

    CodeId make_product(double coefficient, std::vector<CodeId> numerator, std::vector<CodeId> denominator) {
        CodeNode product;
        product.kind = CodeKind::product;
        product.number = coefficient;
        product.numerator_size = numerator.size();
        product.operands = std::move(numerator);
        product.operands.insert(product.operands.end(), denominator.begin(), denominator.end());
        return make(std::move(product));
    }

    CodeId make(CodeNode node) {
        std::vector<std::uint64_t> words{std::bit_cast<std::uint64_t>(node.number), node.numerator_size,
                                         static_cast<std::uint64_t>(node.power_form),
                                         static_cast<std::uint64_t>(node.repetitions)};
        words.insert(words.end(), node.operands.begin(), node.operands.end());
        for (double c : node.coefficients) words.push_back(std::bit_cast<std::uint64_t>(c));
        auto key = std::make_tuple(node.kind, node.name, std::move(words));
        if (auto found = ids_.find(key); found != ids_.end()) return found->second;
        const auto id = static_cast<CodeId>(nodes_.size());
        nodes_.push_back(std::move(node));
        ids_.emplace(std::move(key), id);
        return id;
    }

    const CanonicalForm& form_;
    std::vector<CodeNode> nodes_;
    std::map<std::tuple<CodeKind, std::string, std::vector<std::uint64_t>>, CodeId> ids_;
    std::unordered_map<NodeId, Scaled> lowered_;
    std::unordered_map<NodeId, GiNaC::numeric> constants_;
};

// ---------------------------------------------------------------------------
// Printing.

// How tightly a piece of C++ binds; a child binding less tightly than its
// position requires gets parentheses.
enum class Precedence { sum, negation, product, atom };

struct Text {
    std::string text;
    Precedence precedence;
};

std::string wrapped(const Text& t, Precedence required) {
    return t.precedence < required ? "(" + t.text + ")" : t.text;
}

class Printer {
public:
    Printer(const CodeGraph& graph, const std::map<std::string, std::string>& symbol_text,
            const CodegenOptions& options)
        : graph_(graph),
          symbol_text_(symbol_text),
          options_(options),
          uses_(graph.size(), 0),
          visited_(graph.size(), false),
          temporary_names_(graph.size()) {}

    std::string emit(const std::vector<Output>& outputs, const std::vector<Scaled>& values) {
        for (const Scaled& value : values) {
            if (value.core != no_code) count_uses(value.core);
        }
        std::string body;
        for (const Scaled& value : values) {
            if (value.core != no_code) define_temporaries(value.core, body);
        }
        for (std::size_t i = 0; i < outputs.size(); ++i) {
            const Scaled& value = values[i];
            const std::string text = value.core == no_code ? literal(value.coefficient)
                                                           : scaled(value.coefficient, value.core).text;
            body += options_.indent + outputs[i].target + " = " + text + ";\n";
        }
        return body;
    }

private:
    // How often each node's text would appear if nothing were shared.
    void count_uses(CodeId id) {
        if (uses_[id]++ > 0) return;
        const CodeNode& n = graph_.node(id);
        for (CodeId operand : n.operands) count_uses(operand);
        // base * base * base: the base appears once per factor.
        if (n.kind == CodeKind::power && n.power_form == PowerForm::repeated) {
            for (int extra = 1; extra < n.repetitions; ++extra) count_uses(n.operands[0]);
        }
    }

    [[nodiscard]] bool needs_temporary(CodeId id) const {
        const CodeKind kind = graph_.node(id).kind;
        return uses_[id] >= 2 && kind != CodeKind::literal && kind != CodeKind::symbol;
    }

    // Post-order, operands in printing order: a temporary's definition comes
    // after those it reads, and numbers follow first use.
    void define_temporaries(CodeId id, std::string& body) {
        if (visited_[id]) return;
        visited_[id] = true;
        for (CodeId operand : graph_.node(id).operands) define_temporaries(operand, body);
        if (!needs_temporary(id)) return;
        const std::string definition = print_definition(id).text;
        temporary_names_[id] = options_.temp_prefix + std::to_string(temporary_count_++);
        body += options_.indent + "const " + options_.scalar + " " + temporary_names_[id] + " = " + definition +
                ";\n";
    }

    Text reference(CodeId id) const {
        if (!temporary_names_[id].empty()) return {temporary_names_[id], Precedence::atom};
        return print_definition(id);
    }

    Text print_definition(CodeId id) const {
        const CodeNode& n = graph_.node(id);
        switch (n.kind) {
            case CodeKind::literal: return {literal(n.number), Precedence::atom};
            case CodeKind::symbol: return {symbol_text(n.name), Precedence::atom};
            case CodeKind::call: {
                std::string text = n.name + "(";
                for (std::size_t i = 0; i < n.operands.size(); ++i) {
                    if (i > 0) text += ", ";
                    text += reference(n.operands[i]).text;
                }
                return {text + ")", Precedence::atom};
            }
            case CodeKind::power: return print_power(n);
            case CodeKind::product: return print_product(n, n.number);
            case CodeKind::sum: return print_sum(n);
        }
        throw std::logic_error("cxx codegen: unexpected code node");
    }

    Text print_power(const CodeNode& n) const {
        const std::string base = reference(n.operands[0]).text;
        switch (n.power_form) {
            case PowerForm::repeated: {
                std::string text = base;
                for (int i = 1; i < n.repetitions; ++i) text += " * " + base;
                return {text, Precedence::product};
            }
            case PowerForm::square_root: return {"std::sqrt(" + base + ")", Precedence::atom};
            case PowerForm::general:
                return {"std::pow(" + base + ", " + reference(n.operands[1]).text + ")", Precedence::atom};
        }
        throw std::logic_error("cxx codegen: unexpected power form");
    }

    Text print_product(const CodeNode& n, double coefficient) const {
        std::string numerator;
        for (std::size_t i = 0; i < n.numerator_size; ++i) {
            if (i > 0) numerator += " * ";
            numerator += wrapped(reference(n.operands[i]), Precedence::product);
        }
        Text result{"", Precedence::product};
        if (numerator.empty()) {
            result.text = literal(coefficient);
        } else if (coefficient == 1.0) {
            result.text = numerator;
        } else if (coefficient == -1.0) {
            result = {"-" + numerator, Precedence::negation};
        } else {
            result.text = literal(coefficient) + " * " + numerator;
        }

        const std::size_t denominator_size = n.operands.size() - n.numerator_size;
        if (denominator_size == 1) {
            result.text += " / " + wrapped(reference(n.operands.back()), Precedence::atom);
        } else if (denominator_size > 1) {
            result.text += " / (";
            for (std::size_t i = n.numerator_size; i < n.operands.size(); ++i) {
                if (i > n.numerator_size) result.text += " * ";
                result.text += wrapped(reference(n.operands[i]), Precedence::product);
            }
            result.text += ")";
        }
        return result;
    }

    Text print_sum(const CodeNode& n) const {
        std::string text = wrapped(scaled(n.coefficients.front(), n.operands.front()), Precedence::negation);
        for (std::size_t i = 1; i < n.operands.size(); ++i) {
            const double coefficient = n.coefficients[i];
            text += coefficient < 0.0 ? " - " : " + ";
            text += wrapped(scaled(std::abs(coefficient), n.operands[i]), Precedence::product);
        }
        if (n.number != 0.0) text += (n.number < 0.0 ? " - " : " + ") + literal(std::abs(n.number));
        return {text, Precedence::sum};
    }

    Text scaled(double coefficient, CodeId core) const {
        // Fold the coefficient into an inline product: T(2.0) / x, not T(2.0) * T(1.0) / x.
        if (temporary_names_[core].empty() && graph_.node(core).kind == CodeKind::product) {
            return print_product(graph_.node(core), coefficient * graph_.node(core).number);
        }
        const Text core_text = reference(core);
        if (coefficient == 1.0) return core_text;
        if (coefficient == -1.0) return {"-" + wrapped(core_text, Precedence::product), Precedence::negation};
        return {literal(coefficient) + " * " + wrapped(core_text, Precedence::product), Precedence::product};
    }

    std::string literal(double value) const {
        // -0.0 only arises from a constant that underflowed; print it as 0.0.
        return options_.scalar + "(" + cxx_literal(value == 0.0 ? 0.0 : value) + ")";
    }

    const std::string& symbol_text(const std::string& name) const {
        const auto found = symbol_text_.find(name);
        if (found == symbol_text_.end()) {
            throw std::invalid_argument("cxx codegen: no C++ text given for symbol '" + name + "'");
        }
        return found->second;
    }

    const CodeGraph& graph_;
    const std::map<std::string, std::string>& symbol_text_;
    const CodegenOptions& options_;
    std::vector<int> uses_;
    std::vector<bool> visited_;
    std::vector<std::string> temporary_names_;
    int temporary_count_ = 0;
};

}  // namespace

std::string emit_straight_line(const std::vector<Output>& outputs,
                               const std::map<std::string, std::string>& symbol_text,
                               const CodegenOptions& options) {
    const DigitsGuard digits(folding_digits);
    CanonicalForm form;
    std::vector<NodeId> roots;
    roots.reserve(outputs.size());
    for (const Output& output : outputs) roots.push_back(form.intern(output.value));

    CodeGraph graph(form);
    std::vector<Scaled> values;
    values.reserve(roots.size());
    for (NodeId root : roots) values.push_back(graph.lower(root));
    return Printer(graph, symbol_text, options).emit(outputs, values);
}

}  // namespace ambc::emit
