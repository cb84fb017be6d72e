// Products GiNaC need not evaluate again. Every product GiNaC evaluates
// re-evaluates each powered factor in it (a power of a sum scans the sum for
// its integer content, a root of a number computes the root to decide whether
// it is exact): the bulk of derive()'s cost. When a product is built from
// evaluated factors in a way that cannot change any of them, it is already in
// evaluated form, and these helpers mark it so.
#pragma once

#include <ginac/ginac.h>

#include <cstddef>

namespace ambc::model {

// The number of non-numeric factors of a product. Taken by basic& because
// wrapping a not yet evaluated product in an ex would evaluate it; and only
// the last operand is looked at, since op(i) of a powered factor builds and
// evaluates that power (the last operand is the numeric coefficient if any).
inline std::size_t factor_count(const GiNaC::basic& product) {
    const std::size_t operands = product.nops();
    return GiNaC::is_exactly_a<GiNaC::numeric>(product.op(operands - 1)) ? operands - 1 : operands;
}

// a*b for two evaluated products with no base in common (mu0/g_j times
// -P_k N_k/S for j != k: the off-diagonal entries of V). Their factors are
// already in GiNaC's evaluated form, and with no base shared the merged,
// sorted factor list is the evaluated form of the product too: mul::eval
// would only re-evaluate every power in it (the costly part: (Σ A/g)^-1 scans
// all n terms) to find nothing to change. So the product is marked
// evaluated as built. If a base is shared after all (two poles with the same
// gap), the merge combined factors and the product is evaluated normally.
inline GiNaC::ex disjoint_product(const GiNaC::ex& a, const GiNaC::ex& b) {
    if (!GiNaC::is_exactly_a<GiNaC::mul>(a) || !GiNaC::is_exactly_a<GiNaC::mul>(b)) return a * b;
    const auto& product = GiNaC::dynallocate<GiNaC::mul>(a, b);
    if (factor_count(product) != factor_count(GiNaC::ex_to<GiNaC::mul>(a)) + factor_count(GiNaC::ex_to<GiNaC::mul>(b)))
        return product;
    product.setflag(GiNaC::status_flags::evaluated);
    return product;
}

// c*m for an evaluated product m and a nonzero number c (K's entries:
// c * n^(1/2)/n). Only the numeric coefficient changes, which changes nothing
// in mul::eval's rules unless the coefficient becomes 1 (then a single factor
// would stand alone): in that case, and for anything but a product, GiNaC
// evaluates as usual.
inline GiNaC::ex scaled_product(const GiNaC::numeric& c, const GiNaC::ex& m) {
    if (!GiNaC::is_exactly_a<GiNaC::mul>(m) || c.is_zero()) return c * m;
    const auto& product = GiNaC::dynallocate<GiNaC::mul>(m, GiNaC::ex(c));
    if (!GiNaC::is_exactly_a<GiNaC::numeric>(product.op(product.nops() - 1))) return product;  // coefficient 1
    product.setflag(GiNaC::status_flags::evaluated);
    return product;
}

}  // namespace ambc::model
