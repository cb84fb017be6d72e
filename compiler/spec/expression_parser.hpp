// The expression language of spec strings: `g0 - x*cos(theta)`, `4.91e-4`,
// `pi*(r_out^2 - r_in^2)`.
//
// GiNaC's own parser is not used: it reports no positions, and it reads
// decimal literals as floating-point numbers, after which nothing simplifies
// exactly. This parser reads every literal as an exact rational and resolves
// every name while parsing, so what comes out is an exact expression in the
// values of the scope (in practice: rationals, Pi and the dof realsymbols).
//
// Grammar, loosest binding first:
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := ('+' | '-') unary | power
//   power   := primary ('^' unary)?      right-associative; -x^2 is -(x^2)
//   primary := number | name | function '(' sum ')' | '(' sum ')'
//   number  := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]   (or '.' digits ...)
//   function:= sin | cos | tan | sqrt | exp | log | atan
#pragma once

#include <ginac/ginac.h>

#include <exception>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "ir/diagnostics.hpp"

namespace ambc::spec {

using SymbolTable = std::map<std::string, GiNaC::ex>;

// What a name means at one place in the spec.
struct NameScope {
    SymbolTable values;
    // Names that exist in the spec but not here, with the reason shown in
    // parentheses after "undefined name 'theta'", e.g. "this pole has no angle".
    std::map<std::string, std::string> unavailable;
    // Names whose own definition failed. That failure is already reported, so
    // a use of such a name aborts the expression without a second message.
    std::set<std::string> broken;
};

// Thrown instead of SpecError when an expression uses a name in
// NameScope::broken: the root cause has a diagnostic already, and a second
// one ("undefined name 'A'") would only mislead.
class AlreadyReported : public std::exception {
public:
    [[nodiscard]] const char* what() const noexcept override { return "error already reported"; }
};

// `pi` (GiNaC::Pi), `deg` (Pi/180) and `mu0` (4*Pi/10^7): names every spec
// expression may use.
[[nodiscard]] const SymbolTable& builtin_constants();

// The names of the functions the grammar knows.
[[nodiscard]] const std::vector<std::string>& builtin_functions();

// Parses `text`, whose first character is at `start`. Throws SpecError whose
// single diagnostic points at the offending character (start.column plus its
// offset in `text`), or AlreadyReported (see NameScope::broken).
[[nodiscard]] GiNaC::ex parse_expression(std::string_view text, const NameScope& names,
                                         const SourceLocation& start);
[[nodiscard]] GiNaC::ex parse_expression(std::string_view text, const SymbolTable& names,
                                         const SourceLocation& start);

// Every symbol `e` depends on (for the spec: the dof realsymbols it uses).
[[nodiscard]] GiNaC::exset free_symbols(const GiNaC::ex& e);

// Optimal-string-alignment distance: insertions, deletions, substitutions and
// swaps of neighbours each cost one, so "gpa" is one edit from "gap".
[[nodiscard]] int edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word` if it is a plausible typo: at most one
// edit per three characters of the longer word and never more than two, and
// fewer edits than it has characters (so "q" does not suggest "x", nor "foo"
// "cos"). Ties go to the candidate listed first.
[[nodiscard]] std::optional<std::string> closest_name(std::string_view word,
                                                      const std::vector<std::string>& candidates);

// " (did you mean 'gap'?)" or "".
[[nodiscard]] std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace ambc::spec
