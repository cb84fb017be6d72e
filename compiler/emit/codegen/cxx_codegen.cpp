#include "emit/codegen/cxx_codegen.hpp"

#include <algorithm>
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

#include "emit/codegen/canonical_order.hpp"
#include "ir/constant_value.hpp"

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
// The coefficient is exact (a rational, or a 30-digit float for pi and
// roots), so that A N / A is exactly N and equal factors are recognised.
struct Scaled {
    GiNaC::numeric coefficient = 1;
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
    CodeGraph(const CanonicalForm& form, std::map<std::string, NodeId> bound)
        : form_(form), bound_(std::move(bound)) {}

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
        if (!n.has_symbols) return {real_constant(id), no_code};
        switch (n.kind) {
            case NodeKind::symbol: {
                // A bound symbol is its value: one node wherever it is read.
                if (auto binding = bound_.find(n.name); binding != bound_.end()) return lower(binding->second);
                CodeNode symbol;
                symbol.kind = CodeKind::symbol;
                symbol.name = n.name;
                return {1, make(std::move(symbol))};
            }
            case NodeKind::function: return {1, lower_call(n)};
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
        if (form_.is_reciprocal_power(id)) return reciprocal_factor(id);
        const CanonicalNode& n = form_.node(id);
        const NodeId base = n.operands[0];
        const NodeId exponent = n.operands[1];
        if (form_.node(exponent).kind == NodeKind::number && form_.number(exponent).is_real()) {
            const GiNaC::numeric& e = form_.number(exponent);
            const Scaled lowered = lower(base);
            // (c x)^k = c^k x^k: the coefficient stays a literal, x^k shares with other powers of x.
            if (e.is_integer() && lowered.core != no_code) {
                return {lowered.coefficient.power(e), positive_power(lowered.core, e)};
            }
            return {1, positive_power(materialize(lowered), e)};
        }
        return {1, make_power(materialize(lower(base)), materialize(lower(exponent)), PowerForm::general, 0)};
    }

    // base^(-r) as a factor that multiplies: the reciprocal of the base, once,
    // to the power r when r is an integer (so 1/g and 1/g^2 share the one
    // division), else the reciprocal of base^r.
    Scaled reciprocal_factor(NodeId reciprocal_power) {
        const CanonicalNode& n = form_.node(reciprocal_power);
        const GiNaC::numeric r = -form_.number(n.operands[1]);
        const Scaled base = lower(n.operands[0]);
        if (base.coefficient.is_zero()) throw std::invalid_argument("cxx codegen: division by zero");
        if (base.core == no_code) return {base.coefficient.power(-r), no_code};  // a name bound to a constant
        if (r.is_integer()) return {base.coefficient.power(-r), positive_power(reciprocal(base.core), r)};
        return {1, reciprocal(positive_power(materialize(base), r))};
    }

    // 1/d: a product with d as its only denominator factor.
    CodeId reciprocal(CodeId d) { return make_product(1.0, {}, {d}); }

    Scaled lower_product(const CanonicalNode& n) {
        GiNaC::numeric coefficient = 1;
        std::vector<CodeId> numerator;
        for (NodeId factor : n.operands) {
            if (!form_.node(factor).has_symbols) {
                coefficient *= real_constant(factor);
            } else {
                const Scaled lowered = lower(factor);
                coefficient *= lowered.coefficient;
                if (lowered.core != no_code) numerator.push_back(lowered.core);
            }
        }
        if (coefficient.is_zero()) return {0, no_code};
        if (numerator.size() == 1) return {coefficient, numerator.front()};
        if (numerator.empty()) return {coefficient, no_code};
        return {coefficient, make_product(1.0, std::move(numerator), {})};
    }

    Scaled lower_sum(const CanonicalNode& n) {
        GiNaC::numeric constant = 0;
        std::vector<GiNaC::numeric> coefficients;
        std::vector<CodeId> cores;
        for (NodeId term : n.operands) {
            if (!form_.node(term).has_symbols) {
                constant += real_constant(term);
                continue;
            }
            const Scaled lowered = lower(term);
            if (lowered.coefficient.is_zero()) continue;
            if (lowered.core == no_code) {
                constant += lowered.coefficient;
                continue;
            }
            coefficients.push_back(lowered.coefficient);
            cores.push_back(lowered.core);
        }
        if (cores.empty()) return {constant, no_code};
        if (cores.size() == 1 && constant.is_zero()) return {coefficients.front(), cores.front()};
        // c a - c b + c d = c (a - b + d): the common factor joins the
        // coefficient outside, where it folds into whatever reads the sum
        // (A/g_1 + A/g_2 in a denominator costs no multiplication by A).
        GiNaC::numeric common = 1;
        const GiNaC::numeric magnitude = GiNaC::abs(coefficients.front());
        if (constant.is_zero() && !magnitude.is_equal(1) && std::all_of(coefficients.begin(), coefficients.end(), [&](const GiNaC::numeric& c) {
                return GiNaC::abs(c).is_equal(magnitude);
            })) {
            common = coefficients.front();
            for (GiNaC::numeric& c : coefficients) c = c.is_equal(common) ? 1 : -1;
        }
        CodeNode sum;
        sum.kind = CodeKind::sum;
        sum.number = real_to_double(constant);
        sum.operands = std::move(cores);
        for (const GiNaC::numeric& c : coefficients) sum.coefficients.push_back(real_to_double(c));
        return {common, make(std::move(sum))};
    }

    GiNaC::numeric real_constant(NodeId id) {
        const GiNaC::numeric value = constant_value(id);
        real_to_double(value);  // throws for a complex constant
        return value;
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

    CodeId materialize(const Scaled& s) {
        if (s.core == no_code) return make_literal(real_to_double(s.coefficient));
        if (s.coefficient.is_equal(1)) return s.core;
        return make_product(real_to_double(s.coefficient), {s.core}, {});
    }

    // base^exponent for a positive number exponent.
    CodeId positive_power(CodeId base, const GiNaC::numeric& exponent) {
        if (exponent.is_equal(1)) return base;
        if (exponent.is_integer() && exponent >= 2 && exponent <= 4) {
            return make_power(base, make_literal(real_to_double(exponent)), PowerForm::repeated, exponent.to_int());
        }
        if (exponent.is_integer() && exponent > 4) {  // by squaring: x^9 = (x^4)^2 x
            const GiNaC::numeric half = GiNaC::iquo(exponent, GiNaC::numeric(2));
            const CodeId square = make_power(positive_power(base, half), make_literal(2.0), PowerForm::repeated, 2);
            return exponent.is_even() ? square : make_product(1.0, {square, base}, {});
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
    std::map<std::string, NodeId> bound_;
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

// The pieces of an expression between its binary + and - (written with a
// space either side, so never a sign or an exponent's): at parenthesis depth
// 0 only, or at any depth.
std::vector<std::string> sum_pieces(const std::string& expression, bool any_depth) {
    std::vector<std::string> pieces;  // the first term, then "+ term" / "- term"
    int depth = 0;
    std::size_t begin = 0;
    for (std::size_t i = 0; i + 2 < expression.size(); ++i) {
        const char ch = expression[i];
        if (ch == '(' || ch == '[') ++depth;
        if (ch == ')' || ch == ']') --depth;
        if ((depth == 0 || any_depth) && ch == ' ' && (expression[i + 1] == '+' || expression[i + 1] == '-') &&
            expression[i + 2] == ' ') {
            pieces.push_back(expression.substr(begin, i - begin));
            begin = i + 1;
        }
    }
    pieces.push_back(expression.substr(begin));
    return pieces;
}

// A statement broken at its top-level + and - so that lines stay within
// about 100 columns; continuation lines are indented one step further. A
// term that is still far too long for a line (a sum inside a product or a
// quotient) is broken at the + and - inside it too. A term without a sum in
// it stays whole.
std::string wrapped_statement(const std::string& head, const std::string& expression, const std::string& indent) {
    constexpr std::size_t width = 100;
    if (head.size() + expression.size() + 1 <= width) return head + expression + ";\n";
    std::vector<std::string> segments;
    for (auto& term : sum_pieces(expression, false)) {
        // A fifth over the width is still one term on one line: breaking a
        // quotient's denominator for a few columns reads worse than the overhang.
        if (indent.size() * 2 + term.size() + 1 <= width + width / 5) {
            segments.push_back(std::move(term));
            continue;
        }
        for (auto& piece : sum_pieces(term, true)) segments.push_back(std::move(piece));
    }
    const std::string continuation = indent + indent;
    std::string text = head;
    std::size_t column = head.size();
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const std::string& segment = segments[k];
        if (k > 0 && column + 1 + segment.size() + (k + 1 == segments.size() ? 1 : 0) > width) {
            text += "\n" + continuation;
            column = continuation.size();
        } else if (k > 0) {
            text += " ";
            ++column;
        }
        text += segment;
        column += segment.size();
    }
    return text + ";\n";
}

class Printer {
public:
    Printer(const CodeGraph& graph, const std::map<std::string, std::string>& symbol_text,
            const CodegenOptions& options, std::set<std::string>* symbols_read)
        : graph_(graph),
          symbol_text_(symbol_text),
          options_(options),
          symbols_read_(symbols_read),
          uses_(graph.size(), 0),
          visited_(graph.size(), false),
          hoisted_(graph.size(), false),
          temporary_names_(graph.size()),
          reads_(graph.size()),
          term_order_(graph.size()) {
        for (std::size_t k = 0; k < options.symbol_order.size(); ++k)
            symbol_rank_.emplace(options.symbol_order[k], static_cast<int>(k));
        std::set<std::string> others;  // after the listed ones, by name
        for (CodeId id = 0; id < graph.size(); ++id)
            if (graph.node(id).kind == CodeKind::symbol && symbol_rank_.count(graph.node(id).name) == 0)
                others.insert(graph.node(id).name);
        for (const std::string& name : others) symbol_rank_.emplace(name, static_cast<int>(symbol_rank_.size()));
        // Operands are created before the nodes that read them: one pass in id order.
        for (CodeId id = 0; id < graph.size(); ++id) {
            const CodeNode& n = graph.node(id);
            std::set<int> read;
            if (n.kind == CodeKind::symbol) read.insert(symbol_rank_.at(n.name));
            for (CodeId operand : n.operands) read.insert(reads_[operand].begin(), reads_[operand].end());
            reads_[id].assign(read.begin(), read.end());
            if (n.kind != CodeKind::sum) continue;
            // A sum's terms in index order: by the indices of the symbols each
            // reads, compared lexicographically, so ties on the first index
            // are broken by the next; equal reads keep the canonical order.
            std::vector<std::size_t>& order = term_order_[id];
            for (std::size_t t = 0; t < n.operands.size(); ++t) order.push_back(t);
            std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
                return reads_[n.operands[a]] < reads_[n.operands[b]];
            });
        }
    }

    std::string emit(const std::vector<Output>& outputs, const std::vector<Scaled>& values) {
        for (const Scaled& value : values) {
            if (value.core != no_code) count_uses(value.core);
        }
        // (a + b + ...) / d waits for both sides before it divides; with the
        // reciprocal a temporary the division overlaps the sum and only a
        // multiplication is left at the end. Worth one multiplication where a
        // reciprocal divides a sum computed in place.
        for (CodeId id = 0; id < graph_.size(); ++id) {
            const CodeNode& n = graph_.node(id);
            if (uses_[id] == 0 || n.kind != CodeKind::product) continue;
            const auto numerator_end = n.operands.begin() + static_cast<std::ptrdiff_t>(n.numerator_size);
            const bool divides_a_sum = std::any_of(n.operands.begin(), numerator_end, [&](CodeId f) {
                return graph_.node(f).kind == CodeKind::sum && uses_[f] == 1;
            });
            if (!divides_a_sum) continue;
            for (auto f = n.operands.begin(); f != numerator_end; ++f)
                if (is_reciprocal(*f)) hoisted_[*f] = true;
        }
        std::string body;
        for (const Scaled& value : values) {
            if (value.core != no_code) define_temporaries(value.core, body);
        }
        for (std::size_t i = 0; i < outputs.size(); ++i) {
            const Scaled& value = values[i];
            const double coefficient = real_to_double(value.coefficient);
            const std::string text =
                value.core == no_code ? literal(coefficient) : scaled(coefficient, value.core).text;
            body += wrapped_statement(options_.indent + outputs[i].target + " = ", text, options_.indent);
        }
        return body;
    }

private:
    // How often each node's text would appear if nothing were shared.
    void count_uses(CodeId id) {
        if (uses_[id]++ > 0) return;
        const CodeNode& n = graph_.node(id);
        for (CodeId operand : n.operands) count_uses(operand);
        // base * base * base: the base appears once per factor; (1/d)^k, unless
        // 1/d is read elsewhere too, prints as 1/(d * d ...): d appears k times.
        if (n.kind == CodeKind::power && n.power_form == PowerForm::repeated) {
            const CodeId base = n.operands[0];
            const CodeId repeated = is_reciprocal(base) ? graph_.node(base).operands.front() : base;
            for (int extra = 1; extra < n.repetitions; ++extra) count_uses(repeated);
        }
    }

    [[nodiscard]] bool needs_temporary(CodeId id) const {
        const CodeKind kind = graph_.node(id).kind;
        return (uses_[id] >= 2 || hoisted_[id]) && kind != CodeKind::literal && kind != CodeKind::symbol;
    }

    // Post-order, operands in printing order: a temporary's definition comes
    // after those it reads, and numbers follow first use.
    void define_temporaries(CodeId id, std::string& body) {
        if (visited_[id]) return;
        visited_[id] = true;
        const CodeNode& n = graph_.node(id);
        if (n.kind == CodeKind::sum) {
            for (std::size_t t : term_order_[id]) define_temporaries(n.operands[t], body);
        } else {
            for (CodeId operand : n.operands) define_temporaries(operand, body);
        }
        if (!needs_temporary(id)) return;
        const std::string definition = print_definition(id).text;
        temporary_names_[id] = options_.temp_prefix + std::to_string(temporary_count_++);
        body += wrapped_statement(options_.indent + "const " + options_.scalar + " " + temporary_names_[id] + " = ",
                                  definition, options_.indent);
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
            case CodeKind::sum: return print_sum(id);
        }
        throw std::logic_error("cxx codegen: unexpected code node");
    }

    // (1/d)^k with 1/d read nowhere else: d * d ..., to divide by.
    [[nodiscard]] bool is_unshared_reciprocal_power(CodeId id) const {
        const CodeNode& n = graph_.node(id);
        return n.kind == CodeKind::power && n.power_form == PowerForm::repeated && is_reciprocal(n.operands[0]) &&
               temporary_names_[n.operands[0]].empty();
    }

    Text print_power(const CodeNode& n) const {
        if (n.power_form == PowerForm::repeated && is_reciprocal(n.operands[0]) &&
            temporary_names_[n.operands[0]].empty()) {
            std::string divisor;
            for (int i = 0; i < n.repetitions; ++i)
                divisor += (i > 0 ? " * " : "") +
                           wrapped(reference(graph_.node(n.operands[0]).operands.front()), Precedence::product);
            return {literal(1.0) + " / (" + divisor + ")", Precedence::product};
        }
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

    // A reciprocal 1/d: a product with no numerator and d as its denominator.
    [[nodiscard]] bool is_reciprocal(CodeId id) const {
        const CodeNode& n = graph_.node(id);
        return n.kind == CodeKind::product && n.numerator_size == 0 && n.operands.size() == 1 && n.number == 1.0;
    }

    Text print_product(const CodeNode& n, double coefficient) const {
        // A reciprocal read once divides where it is used: x / d, not x * (T(1.0) / d).
        std::vector<CodeId> denominator(n.operands.begin() + static_cast<std::ptrdiff_t>(n.numerator_size),
                                        n.operands.end());
        std::string numerator;
        for (std::size_t i = 0; i < n.numerator_size; ++i) {
            const CodeId factor = n.operands[i];
            if (temporary_names_[factor].empty() && is_reciprocal(factor)) {
                denominator.push_back(graph_.node(factor).operands.front());
                continue;
            }
            if (temporary_names_[factor].empty() && is_unshared_reciprocal_power(factor)) {
                const CodeNode& power = graph_.node(factor);
                const CodeId divisor = graph_.node(power.operands[0]).operands.front();
                for (int i = 0; i < power.repetitions; ++i) denominator.push_back(divisor);
                continue;
            }
            if (!numerator.empty()) numerator += " * ";
            numerator += wrapped(reference(factor), Precedence::product);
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

        if (denominator.size() == 1) {
            result.text += " / " + wrapped(reference(denominator.front()), Precedence::atom);
        } else if (denominator.size() > 1) {
            result.text += " / (";
            for (std::size_t i = 0; i < denominator.size(); ++i) {
                if (i > 0) result.text += " * ";
                result.text += wrapped(reference(denominator[i]), Precedence::product);
            }
            result.text += ")";
        }
        return result;
    }

    // Terms whose coefficients are equal in magnitude share one multiplication:
    // T(c) * (a - b + d), not T(c) * a - T(c) * b + T(c) * d. Groups in the
    // order of their first term; a group of one prints as before.
    Text print_sum(CodeId id) const {
        const CodeNode& n = graph_.node(id);
        std::vector<std::vector<std::size_t>> groups;
        for (std::size_t i : term_order_[id]) {
            const double magnitude = std::abs(n.coefficients[i]);
            auto group = std::find_if(groups.begin(), groups.end(), [&](const std::vector<std::size_t>& g) {
                return std::abs(n.coefficients[g.front()]) == magnitude;
            });
            if (group == groups.end() || magnitude == 1.0) {
                groups.push_back({i});
            } else {
                group->push_back(i);
            }
        }
        std::vector<Text> parts;  // one per group, each with its sign folded in
        for (const auto& group : groups) {
            if (group.size() == 1) {
                parts.push_back(scaled(n.coefficients[group.front()], n.operands[group.front()]));
                continue;
            }
            const double factor = n.coefficients[group.front()];
            std::string inner = wrapped(reference(n.operands[group.front()]), Precedence::negation);
            for (std::size_t t = 1; t < group.size(); ++t) {
                const std::size_t i = group[t];
                inner += n.coefficients[i] == factor ? " + " : " - ";
                inner += wrapped(reference(n.operands[i]), Precedence::product);
            }
            parts.push_back({literal(factor) + " * (" + inner + ")", Precedence::product});
        }
        std::string text = wrapped(parts.front(), Precedence::negation);
        for (std::size_t g = 1; g < parts.size(); ++g) {
            // A part that starts with a minus sign or a negative literal reads as a subtraction.
            std::string part = wrapped(parts[g], Precedence::negation);
            if (part.rfind("-", 0) == 0) {
                text += " - " + part.substr(1);
            } else if (part.rfind(options_.scalar + "(-", 0) == 0) {
                text += " - " + options_.scalar + "(" + part.substr(options_.scalar.size() + 2);
            } else {
                text += " + " + part;
            }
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
        if (symbols_read_ != nullptr) symbols_read_->insert(name);
        return found->second;
    }

    const CodeGraph& graph_;
    const std::map<std::string, std::string>& symbol_text_;
    const CodegenOptions& options_;
    std::set<std::string>* symbols_read_;
    std::vector<int> uses_;
    std::vector<bool> visited_;
    std::vector<bool> hoisted_;  // reciprocals given a temporary although read once
    std::vector<std::string> temporary_names_;
    std::vector<std::vector<int>> reads_;  // per node: ranks of the symbols it reads, ascending
    std::vector<std::vector<std::size_t>> term_order_;  // per sum node: its terms in index order
    std::map<std::string, int> symbol_rank_;
    int temporary_count_ = 0;
};

}  // namespace

std::string emit_straight_line(const std::vector<Output>& outputs,
                               const std::map<std::string, std::string>& symbol_text,
                               const CodegenOptions& options) {
    return emit_straight_line({}, outputs, symbol_text, options);
}

std::string emit_straight_line(const std::vector<Binding>& bindings, const std::vector<Output>& outputs,
                               const std::map<std::string, std::string>& symbol_text,
                               const CodegenOptions& options, std::set<std::string>* symbols_read) {
    const ir::DigitsGuard digits(folding_digits);
    CanonicalForm form;
    std::map<std::string, NodeId> bound;
    for (const Binding& binding : bindings) {
        if (!bound.emplace(binding.symbol, form.intern(binding.value)).second) {
            throw std::invalid_argument("cxx codegen: symbol '" + binding.symbol + "' bound twice");
        }
    }
    std::vector<NodeId> roots;
    roots.reserve(outputs.size());
    for (const Output& output : outputs) roots.push_back(form.intern(output.value));

    CodeGraph graph(form, std::move(bound));
    std::vector<Scaled> values;
    values.reserve(roots.size());
    for (NodeId root : roots) values.push_back(graph.lower(root));
    Printer printer(graph, symbol_text, options, symbols_read);
    return printer.emit(outputs, values);
}

}  // namespace ambc::emit
