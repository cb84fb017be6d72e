// GiNaC expressions -> straight-line C++ with common-subexpression elimination.
//
// The text is a function of the mathematics only: operands follow the
// canonical order of emit/codegen/canonical_order.hpp and temporaries are numbered in
// the order they are emitted, so the same expressions give byte-identical
// code whatever GiNaC's internal operand order, symbol objects or addresses.
//
// Layout: a sum's terms in index order (see CodegenOptions::symbol_order),
// statements wrapped at about 100 columns at their top-level + and -.
//
// What the emitted code does:
//  * Every symbol-free subexpression (pi, sqrt(2), cos(7/18*pi), 1/5*sqrt(5),
//    and the symbol-free factors of a product or terms of a sum, taken
//    together) is evaluated at 30 significant digits and printed as one
//    literal `T(...)`. Exact zeros are dropped; a zero output prints T(0.0).
//  * A subexpression used more than once across all outputs becomes one
//    temporary `const T tN = ...;`, defined before its first use. A product's
//    numeric coefficient is kept apart, so -2*a*b and a*b share `a * b`.
//  * Divisions cost most: each distinct divisor d is divided once. Where 1/d
//    is read more than once it becomes a temporary `T(1.0) / d` that the
//    readers multiply by, and d^-k is that reciprocal to the power k, so 1/g
//    and 1/g^2 share one division; a reciprocal read once prints as x / d,
//    except that (a + b + ...) / d becomes t = 1/d and (a + b + ...) * t, so
//    the division runs while the sum is summed.
//  * Powers: integer exponents by repeated multiplication, 2..4 directly and
//    higher ones by squaring (the base, if not a symbol, gets a temporary), a
//    numeric coefficient of the base raised apart ((2x)^2 = 4 x*x); 1/2 as
//    std::sqrt; anything else as std::pow(base, exponent).
//  * sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh exp log
//    abs become the std:: functions of <cmath>; any other function throws
//    std::invalid_argument.
//
// The caller's template supplies `T` and includes <cmath>. Temporaries are
// named temp_prefix + number: keep symbol_text clear of those names.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <ginac/ginac.h>

namespace ambc::emit {

struct CodegenOptions {
    std::string scalar = "T";  // literals print as T(0.5); temporaries as `const T tN = ...;`
    std::string indent = "    ";
    std::string temp_prefix = "t";
    // Symbol names in index order (currents[0], currents[1], ..., then the
    // dofs): a sum's terms print in this order. Unlisted symbols follow, by name.
    std::vector<std::string> symbol_order;
};

struct Output {
    std::string target;  // a C++ lvalue, e.g. "force[0]"
    GiNaC::ex value;
};

// symbol_text maps a symbol name to the C++ text that reads it, e.g.
// {"x", "position[0]"}. Returns the body lines, each indented and ending in
// ";\n": temporaries first, in dependency order, then one `target = expr;`
// per output in the given order.
// Throws std::invalid_argument for a symbol missing from symbol_text, an
// unsupported function or expression class, or a constant that is not real.
std::string emit_straight_line(const std::vector<Output>& outputs,
                               const std::map<std::string, std::string>& symbol_text,
                               const CodegenOptions& options = {});

// A name for an intermediate quantity: wherever a symbol named `symbol`
// appears (in an output or in another binding's value) it stands for `value`.
// Bindings are substituted into the code graph, not the expressions, so a
// bound quantity is computed once however often it is read, and GiNaC never
// expands it into its readers (the node potential stays one sum, the flux of
// a pole one product). Bindings that no output reads emit nothing.
struct Binding {
    std::string symbol;
    GiNaC::ex value;
};

// As above, with bindings. symbols_read, when given, receives the names of
// symbol_text entries the code reads (so a caller can mark unread parameters).
// Throws std::invalid_argument also for a symbol bound twice.
std::string emit_straight_line(const std::vector<Binding>& bindings, const std::vector<Output>& outputs,
                               const std::map<std::string, std::string>& symbol_text,
                               const CodegenOptions& options = {},
                               std::set<std::string>* symbols_read = nullptr);

// The shortest text that reads back as exactly `value` (std::to_chars), with
// ".0" appended when it would otherwise be an integer literal: 2 -> "2.0",
// 0.1 -> "0.1", 1e-7 -> "1e-07", 1e22 -> "1e+22", -0.0 -> "-0.0".
// Throws std::invalid_argument for infinities and NaN.
std::string cxx_literal(double value);

}  // namespace ambc::emit
