// Exact, deterministic maths text for reports and golden files.
//
// Operands appear in the canonical order of emit/codegen/canonical_order.hpp, so the
// text depends only on the mathematical structure, never on GiNaC's
// address-dependent internal order. Numbers stay exact (1/1000, 7/18*pi),
// Pi prints as pi, square roots as sqrt(...), powers as x^2, factors with
// negative exponents go to a denominator (x*y/z^2), and sums use " + " and
// " - " between terms.
#pragma once

#include <string>

#include <ginac/ginac.h>

namespace ambc::emit {

// Throws std::invalid_argument for expression classes it cannot print
// (relations, matrices, indexed objects, derivatives of unknown functions).
std::string canonical_text(const GiNaC::ex& e);

}  // namespace ambc::emit
