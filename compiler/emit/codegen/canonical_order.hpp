// A deterministic, structural view of GiNaC expressions shared by every printer.
//
// GiNaC orders the operands of sums and products by hashes that follow memory
// addresses, so its printed text (and exset/exmap iteration) changes from run
// to run. CanonicalForm interns expressions into a hash-consed DAG whose nodes
// are identified by structure alone (symbol names, exact numeric values, node
// kinds) and whose sum and product operands are sorted by a total order
// computed from that structure. Two expressions that are mathematically the
// same tree, however they were built and whichever symbol objects they use,
// become the same node with the same operand order.
//
// GiNaC's hash order also leaks into structure: it makes the base of an
// integer power, and a sum multiplied into a product, "unit normal" by the sign
// of whichever term it happens to store first, so 1/(x - y) in one run is
// -1/(y - x) in the next. Interning redoes that normalisation with the
// canonical first term, and merges the equal bases it can expose.
//
// The order, chosen to read like hand-written maths:
//  * Numbers come before everything else (the coefficient leads a product).
//  * A power is compared as its (base, exponent) pair and anything else as
//    (itself, 1): x < x^2 < x*y, and x^2 < y.
//  * Otherwise constants < symbols < functions < products < sums; symbols and
//    constants by name, functions by name then arguments, products and sums by
//    their sorted operand lists, lexicographically.
//  * The terms of a sum: terms with symbols before symbol-free terms, then by
//    the term without its numeric coefficient, then by that coefficient:
//    x + x^2 + x*y + 7, and -y^2 + 2*x*y + 1/1000.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include <ginac/ginac.h>

namespace ambc::emit {

using NodeId = std::uint32_t;

enum class NodeKind { number, constant, symbol, function, power, mul, add };

struct CanonicalNode {
    NodeKind kind = NodeKind::number;
    // Symbol, constant or function name; for numbers the exact GiNaC text.
    std::string name;
    // The GiNaC leaf (number, constant or symbol); empty for composites.
    GiNaC::ex leaf;
    // Only for functions: lets callers rebuild the function with new arguments.
    unsigned function_serial = 0;
    // add: terms and mul: factors, in canonical order; power: {base, exponent};
    // function: arguments in call order.
    std::vector<NodeId> operands;
    bool has_symbols = false;
    // A term of a sum split as coefficient * rest. For a product with a numeric
    // factor: that number and the product of the other factors; otherwise
    // no coefficient and rest == the node itself.
    bool has_coefficient = false;
    NodeId coefficient = 0;
    NodeId rest = 0;
};

class CanonicalForm {
public:
    CanonicalForm();

    // The node of e, after the sign normalisation described above (so the node
    // of 1/(y - x) is the product -1 * (x - y)^(-1)). Throws
    // std::invalid_argument for expression classes no printer supports
    // (relations, matrices, indexed objects, derivatives of unknown functions).
    NodeId intern(const GiNaC::ex& e);

    [[nodiscard]] const CanonicalNode& node(NodeId id) const { return nodes_[id]; }

    // The total order described above: negative, zero (same node) or positive.
    [[nodiscard]] int compare(NodeId a, NodeId b) const;

    // The numeric value of a number node.
    [[nodiscard]] const GiNaC::numeric& number(NodeId id) const;

    // True for a power node whose exponent is a negative number: it belongs to
    // a denominator.
    [[nodiscard]] bool is_reciprocal_power(NodeId id) const;

private:
    struct NodeKey {
        NodeKind kind = NodeKind::number;
        std::string name;
        std::vector<NodeId> operands;
        auto operator<=>(const NodeKey&) const = default;
    };

    NodeId intern_uncached(const GiNaC::ex& e);
    NodeId make(CanonicalNode node);
    NodeId make_leaf(NodeKind kind, std::string name, const GiNaC::ex& leaf);
    NodeId make_number(const GiNaC::numeric& value);
    NodeId make_power(NodeId base, NodeId exponent);
    NodeId make_product(GiNaC::numeric coefficient, std::vector<NodeId> factors);
    NodeId make_sum(std::vector<NodeId> terms);
    NodeId make_composite(NodeKind kind, std::vector<NodeId> operands);
    NodeId negated_sum(NodeId sum);
    int leading_sign(NodeId sum) const;
    int compare_terms(NodeId a, NodeId b) const;
    int compare_numbers(NodeId a, NodeId b) const;
    int compare_non_powers(NodeId a, NodeId b) const;

    std::vector<CanonicalNode> nodes_;
    std::map<NodeKey, NodeId> ids_by_structure_;
    // Lookup only, never iterated: keyed by GiNaC node address. The expression
    // is kept alive alongside so an address cannot be reused for another node.
    std::unordered_map<const GiNaC::basic*, std::pair<GiNaC::ex, NodeId>> ids_by_address_;
    std::unordered_map<NodeId, NodeId> negated_sums_;
    NodeId one_;
};

}  // namespace ambc::emit
