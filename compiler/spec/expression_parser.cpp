#include "spec/expression_parser.hpp"

#include <algorithm>
#include <cctype>
#include <utility>

namespace ambc::spec {

const SymbolTable& builtin_constants() {
    static const SymbolTable constants = {
        {"pi", GiNaC::Pi},
        {"deg", GiNaC::Pi / 180},
        {"mu0", 4 * GiNaC::Pi / GiNaC::pow(GiNaC::ex(10), 7)},
    };
    return constants;
}

namespace {

using Function = GiNaC::ex (*)(const GiNaC::ex&);

const std::vector<std::pair<std::string, Function>>& function_table() {
    static const std::vector<std::pair<std::string, Function>> table = {
        {"sin", [](const GiNaC::ex& a) -> GiNaC::ex { return GiNaC::sin(a); }},
        {"cos", [](const GiNaC::ex& a) -> GiNaC::ex { return GiNaC::cos(a); }},
        {"tan", [](const GiNaC::ex& a) -> GiNaC::ex { return GiNaC::tan(a); }},
        {"sqrt", [](const GiNaC::ex& a) -> GiNaC::ex { return GiNaC::sqrt(a); }},
        {"exp", [](const GiNaC::ex& a) -> GiNaC::ex { return GiNaC::exp(a); }},
        {"log", [](const GiNaC::ex& a) -> GiNaC::ex { return GiNaC::log(a); }},
        {"atan", [](const GiNaC::ex& a) -> GiNaC::ex { return GiNaC::atan(a); }},
    };
    return table;
}

Function find_function(std::string_view name) {
    for (const auto& [known, function] : function_table())
        if (known == name) return function;
    return nullptr;
}

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// Deep enough for any real formula, shallow enough that "((((...": cannot
// overflow the stack.
constexpr int max_nesting = 200;
// 10^4000 is already far outside anything physical; the bound keeps a typo
// like 1e999999999 from allocating a gigantic exact integer.
constexpr int max_exponent_digits = 4;

class Parser {
public:
    Parser(std::string_view text, const NameScope& names, const SourceLocation& start)
        : text_(text), names_(names), start_(start) {}

    GiNaC::ex parse() {
        skip_space();
        if (at_end()) fail(0, "empty expression");
        GiNaC::ex result = parse_sum();
        skip_space();
        if (!at_end()) {
            if (peek() == ')') fail(pos_, "unbalanced parenthesis: ')' has no matching '('");
            if (is_known_token_start(peek()))
                fail(pos_, "unexpected " + describe_token_at(pos_) + " after a complete expression");
            fail(pos_, unexpected_character(pos_));
        }
        return result;
    }

private:
    std::string_view text_;
    const NameScope& names_;
    SourceLocation start_;
    std::size_t pos_ = 0;
    int depth_ = 0;

    [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
        SourceLocation where = start_;
        where.column += static_cast<int>(offset);
        throw SpecError(where, message);
    }

    [[nodiscard]] bool at_end() const { return pos_ >= text_.size(); }
    [[nodiscard]] char peek() const { return at_end() ? '\0' : text_[pos_]; }

    void skip_space() {
        while (!at_end() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }

    static bool is_known_token_start(char c) {
        return is_name_start(c) || is_digit(c) || c == '.' || std::string_view("+-*/^()").find(c) != std::string_view::npos;
    }

    // "'x'", "'4.5'", "'*'" or "end of expression": what the user sees at a position.
    [[nodiscard]] std::string describe_token_at(std::size_t offset) const {
        if (offset >= text_.size()) return "end of expression";
        std::size_t end = offset + 1;
        if (is_name_start(text_[offset])) {
            while (end < text_.size() && is_name_char(text_[end])) ++end;
        } else if (is_digit(text_[offset]) || text_[offset] == '.') {
            while (end < text_.size() && (is_name_char(text_[end]) || text_[end] == '.')) ++end;
        }
        return "'" + std::string(text_.substr(offset, end - offset)) + "'";
    }

    [[nodiscard]] std::string unexpected_character(std::size_t offset) const {
        return "unexpected character '" + std::string(1, text_[offset]) + "'";
    }

    // Runs one GiNaC operation, turning its exceptions (division by zero,
    // log(0), ...) into a diagnostic at the operator or function name.
    template <typename Operation>
    GiNaC::ex evaluate_at(std::size_t offset, const std::string& what, Operation&& operation) const {
        try {
            return operation();
        } catch (const std::exception& e) {
            fail(offset, "cannot evaluate " + what + ": " + e.what());
        }
    }

    void enter(std::size_t offset) {
        if (++depth_ > max_nesting) fail(offset, "expression nested too deeply");
    }

    GiNaC::ex parse_sum() {
        GiNaC::ex result = parse_product();
        for (;;) {
            skip_space();
            const char op = peek();
            if (op != '+' && op != '-') return result;
            ++pos_;
            const GiNaC::ex rhs = parse_product();
            result = op == '+' ? result + rhs : result - rhs;
        }
    }

    GiNaC::ex parse_product() {
        GiNaC::ex result = parse_unary();
        for (;;) {
            skip_space();
            const char op = peek();
            if (op != '*' && op != '/') return result;
            const std::size_t op_pos = pos_++;
            const GiNaC::ex rhs = parse_unary();
            if (op == '*') {
                result = result * rhs;
            } else {
                if (rhs.is_zero()) fail(op_pos, "division by zero");
                result = evaluate_at(op_pos, "'/'", [&] { return result / rhs; });
            }
        }
    }

    GiNaC::ex parse_unary() {
        skip_space();
        const char op = peek();
        if (op != '+' && op != '-') return parse_power();
        enter(pos_);
        ++pos_;
        GiNaC::ex operand = parse_unary();
        --depth_;
        return op == '-' ? -operand : operand;
    }

    GiNaC::ex parse_power() {
        const GiNaC::ex base = parse_primary();
        skip_space();
        if (peek() != '^') return base;
        const std::size_t op_pos = pos_++;
        enter(op_pos);
        // The exponent is a unary so that 2^-1 works, and a unary contains a
        // power, which makes ^ right-associative: 2^3^2 = 2^9.
        const GiNaC::ex exponent = parse_unary();
        --depth_;
        if (base.is_zero() && GiNaC::is_a<GiNaC::numeric>(exponent) &&
            GiNaC::ex_to<GiNaC::numeric>(exponent).is_negative())
            fail(op_pos, "division by zero");
        return evaluate_at(op_pos, "'^'", [&] { return GiNaC::pow(base, exponent); });
    }

    GiNaC::ex parse_primary() {
        skip_space();
        if (at_end()) fail(pos_, "unexpected end of expression");
        const char c = peek();
        if (is_digit(c) || (c == '.' && pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]))) return parse_number();
        if (is_name_start(c)) return parse_name_or_call();
        if (c == '(') {
            const std::size_t open = pos_++;
            enter(open);
            GiNaC::ex inner = parse_sum();
            expect_closing(open);
            --depth_;
            return inner;
        }
        if (c == ')') {
            if (depth_ == 0) fail(pos_, "unbalanced parenthesis: ')' has no matching '('");
            fail(pos_, "unexpected ')'");
        }
        if (is_known_token_start(c)) fail(pos_, "unexpected " + describe_token_at(pos_));
        fail(pos_, unexpected_character(pos_));
    }

    void expect_closing(std::size_t open) {
        skip_space();
        if (at_end()) fail(open, "unbalanced parenthesis: '(' is never closed");
        if (peek() != ')') {
            if (is_known_token_start(peek())) fail(pos_, "expected ')' before " + describe_token_at(pos_));
            fail(pos_, unexpected_character(pos_));
        }
        ++pos_;
    }

    // Exact: "4.91e-4" is 491 * 10^-6, never a float.
    GiNaC::ex parse_number() {
        const std::size_t begin = pos_;
        GiNaC::numeric mantissa = 0;
        int fraction_digits = 0;
        while (!at_end() && is_digit(peek())) mantissa = mantissa * 10 + (text_[pos_++] - '0');
        if (peek() == '.') {
            ++pos_;
            while (!at_end() && is_digit(peek())) {
                mantissa = mantissa * 10 + (text_[pos_++] - '0');
                ++fraction_digits;
            }
        }
        long exponent = 0;
        if (peek() == 'e' || peek() == 'E') {
            std::size_t p = pos_ + 1;
            int sign = 1;
            if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) {
                if (text_[p] == '-') sign = -1;
                ++p;
            }
            if (p >= text_.size() || !is_digit(text_[p]))
                fail(begin, "malformed number " + describe_token_at(begin) + ": the exponent has no digits");
            int digits = 0;
            while (p < text_.size() && is_digit(text_[p])) {
                if (++digits > max_exponent_digits) fail(begin, "number " + describe_token_at(begin) + " is out of range");
                exponent = exponent * 10 + (text_[p++] - '0');
            }
            exponent *= sign;
            pos_ = p;
        }
        if (!at_end() && peek() == '.') fail(pos_, "malformed number " + describe_token_at(begin));
        const long scale = exponent - fraction_digits;
        const GiNaC::numeric ten(10);
        return scale >= 0 ? GiNaC::ex(mantissa * GiNaC::pow(ten, scale))
                          : GiNaC::ex(mantissa / GiNaC::pow(ten, -scale));
    }

    GiNaC::ex parse_name_or_call() {
        const std::size_t begin = pos_;
        while (!at_end() && is_name_char(peek())) ++pos_;
        const std::string name(text_.substr(begin, pos_ - begin));
        const std::size_t after_name = pos_;
        skip_space();
        if (peek() == '(') return parse_call(name, begin);
        pos_ = after_name;
        return look_up(name, begin);
    }

    GiNaC::ex parse_call(const std::string& name, std::size_t name_pos) {
        const Function function = find_function(name);
        if (function == nullptr) {
            if (names_.values.count(name) != 0) fail(name_pos, "'" + name + "' is not a function");
            fail(name_pos, "unknown function '" + name + "'" + did_you_mean(name, builtin_functions()));
        }
        const std::size_t open = pos_++;
        enter(open);
        skip_space();
        if (peek() == ')') fail(pos_, "function '" + name + "' needs an argument");
        const GiNaC::ex argument = parse_sum();
        skip_space();
        if (peek() == ',') fail(pos_, "function '" + name + "' takes one argument");
        expect_closing(open);
        --depth_;
        return evaluate_at(name_pos, name + "()", [&] { return function(argument); });
    }

    GiNaC::ex look_up(const std::string& name, std::size_t name_pos) const {
        if (const auto it = names_.values.find(name); it != names_.values.end()) return it->second;
        if (names_.broken.count(name) != 0) throw AlreadyReported();
        if (const auto it = names_.unavailable.find(name); it != names_.unavailable.end())
            fail(name_pos, "undefined name '" + name + "' (" + it->second + ")");
        if (find_function(name) != nullptr)
            fail(name_pos, "function '" + name + "' needs an argument in parentheses: " + name + "(...)");
        std::vector<std::string> known;
        known.reserve(names_.values.size());
        for (const auto& entry : names_.values) known.push_back(entry.first);
        fail(name_pos, "undefined name '" + name + "'" + did_you_mean(name, known));
    }
};

}  // namespace

const std::vector<std::string>& builtin_functions() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const auto& entry : function_table()) out.push_back(entry.first);
        return out;
    }();
    return names;
}

GiNaC::ex parse_expression(std::string_view text, const NameScope& names, const SourceLocation& start) {
    return Parser(text, names, start).parse();
}

GiNaC::ex parse_expression(std::string_view text, const SymbolTable& names, const SourceLocation& start) {
    NameScope scope;
    scope.values = names;
    return parse_expression(text, scope, start);
}

GiNaC::exset free_symbols(const GiNaC::ex& e) {
    GiNaC::exset symbols;
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
        if (GiNaC::is_a<GiNaC::symbol>(*it)) symbols.insert(*it);
    return symbols;
}

int edit_distance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size();
    const std::size_t m = b.size();
    std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
    for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 1; j <= m; ++j) {
            const int substitution = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + substitution});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[n][m];
}

std::optional<std::string> closest_name(std::string_view word, const std::vector<std::string>& candidates) {
    std::optional<std::string> best;
    int best_distance = 3;
    for (const auto& candidate : candidates) {
        const int distance = edit_distance(word, candidate);
        // Short names tolerate fewer edits: "foo" is two edits from "cos",
        // which is a different word, not a typo of it.
        const int longer = static_cast<int>(std::max(word.size(), candidate.size()));
        const int tolerated = std::min(2, (longer + 2) / 3);
        if (distance < best_distance && distance <= tolerated && distance < longer) {
            best = candidate;
            best_distance = distance;
        }
    }
    return best;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
    const auto suggestion = closest_name(word, candidates);
    return suggestion ? " (did you mean '" + *suggestion + "'?)" : std::string();
}

}  // namespace ambc::spec
