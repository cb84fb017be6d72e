#include "emit/codegen/canonical_order.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ambc::emit {

namespace {

std::string ginac_text(const GiNaC::ex& e) {
    std::ostringstream out;
    out << e;
    return out.str();
}

int rank_of(NodeKind kind) {
    switch (kind) {
        case NodeKind::constant: return 0;
        case NodeKind::symbol: return 1;
        case NodeKind::function: return 2;
        case NodeKind::mul: return 3;
        case NodeKind::add: return 4;
        case NodeKind::number:
        case NodeKind::power: break;  // ordered before ranks are consulted
    }
    return -1;
}

int sign_of(int value) { return (value > 0) - (value < 0); }

}  // namespace

CanonicalForm::CanonicalForm() { one_ = intern(GiNaC::ex(1)); }

NodeId CanonicalForm::intern(const GiNaC::ex& e) {
    const GiNaC::basic* address = &GiNaC::ex_to<GiNaC::basic>(e);
    if (auto found = ids_by_address_.find(address); found != ids_by_address_.end()) {
        return found->second.second;
    }
    const NodeId id = intern_uncached(e);
    ids_by_address_.emplace(address, std::make_pair(e, id));
    return id;
}

NodeId CanonicalForm::intern_uncached(const GiNaC::ex& e) {
    using namespace GiNaC;
    if (is_a<numeric>(e)) return make_leaf(NodeKind::number, ginac_text(e), e);
    if (is_a<constant>(e)) return make_leaf(NodeKind::constant, ginac_text(e), e);
    if (is_a<symbol>(e)) return make_leaf(NodeKind::symbol, ex_to<symbol>(e).get_name(), e);
    // Exactly: fderivative derives from function but has no plain name to print.
    if (is_exactly_a<function>(e)) {
        CanonicalNode n;
        n.kind = NodeKind::function;
        n.name = ex_to<function>(e).get_name();
        n.function_serial = ex_to<function>(e).get_serial();
        for (std::size_t i = 0; i < e.nops(); ++i) n.operands.push_back(intern(e.op(i)));
        for (NodeId arg : n.operands) n.has_symbols = n.has_symbols || nodes_[arg].has_symbols;
        return make(std::move(n));
    }
    if (is_exactly_a<power>(e)) return make_power(intern(e.op(0)), intern(e.op(1)));
    if (is_exactly_a<mul>(e) || is_exactly_a<add>(e)) {
        std::vector<NodeId> operands;
        operands.reserve(e.nops());
        for (std::size_t i = 0; i < e.nops(); ++i) operands.push_back(intern(e.op(i)));
        return is_exactly_a<add>(e) ? make_sum(std::move(operands)) : make_product(1, std::move(operands));
    }
    throw std::invalid_argument(std::string("canonical form: unsupported expression (") +
                                ex_to<basic>(e).class_name() + "): " + ginac_text(e));
}

NodeId CanonicalForm::make_leaf(NodeKind kind, std::string name, const GiNaC::ex& leaf) {
    CanonicalNode n;
    n.kind = kind;
    n.name = std::move(name);
    n.leaf = leaf;
    n.has_symbols = kind == NodeKind::symbol;
    return make(std::move(n));
}

NodeId CanonicalForm::make_number(const GiNaC::numeric& value) {
    return make_leaf(NodeKind::number, ginac_text(value), value);
}

// The sign of a sum's canonically first term: the unit-normal form (see the
// header) makes it positive.
int CanonicalForm::leading_sign(NodeId sum) const {
    const CanonicalNode& first = nodes_[nodes_[sum].operands.front()];
    const GiNaC::numeric* coefficient = nullptr;
    if (first.kind == NodeKind::number) coefficient = &GiNaC::ex_to<GiNaC::numeric>(first.leaf);
    if (first.has_coefficient) coefficient = &number(first.coefficient);
    return coefficient != nullptr && coefficient->is_real() && coefficient->is_negative() ? -1 : 1;
}

NodeId CanonicalForm::negated_sum(NodeId sum) {
    if (auto found = negated_sums_.find(sum); found != negated_sums_.end()) return found->second;
    std::vector<NodeId> terms;
    for (NodeId term : std::vector<NodeId>(nodes_[sum].operands)) {
        terms.push_back(nodes_[term].kind == NodeKind::number ? make_number(-number(term))
                                                               : make_product(-1, {term}));
    }
    const NodeId negated = make_sum(std::move(terms));
    negated_sums_.emplace(sum, negated);
    return negated;
}

NodeId CanonicalForm::make_power(NodeId base, NodeId exponent) {
    const bool integer_exponent = nodes_[exponent].kind == NodeKind::number && number(exponent).is_integer();
    if (integer_exponent && nodes_[base].kind == NodeKind::add && leading_sign(base) < 0) {
        const NodeId power = make_composite(NodeKind::power, {negated_sum(base), exponent});
        return number(exponent).is_odd() ? make_product(-1, {power}) : power;
    }
    return make_composite(NodeKind::power, {base, exponent});
}

NodeId CanonicalForm::make_product(GiNaC::numeric coefficient, std::vector<NodeId> factors) {
    // Factors as base^exponent, merged by base: sign normalisation can turn
    // GiNaC's (x - y)*(y - x) into two equal bases.
    std::map<NodeId, GiNaC::numeric> exponents_by_base;
    while (!factors.empty()) {
        const NodeId factor = factors.back();
        factors.pop_back();
        const CanonicalNode& n = nodes_[factor];
        if (n.kind == NodeKind::number) {
            coefficient *= number(factor);
        } else if (n.kind == NodeKind::mul) {
            for (NodeId inner : n.operands) factors.push_back(inner);
        } else if (n.kind == NodeKind::add && leading_sign(factor) < 0) {
            coefficient = -coefficient;
            exponents_by_base[negated_sum(factor)] += 1;
        } else if (n.kind == NodeKind::power && nodes_[n.operands[1]].kind == NodeKind::number) {
            exponents_by_base[n.operands[0]] += number(n.operands[1]);
        } else {
            exponents_by_base[factor] += 1;
        }
    }
    // Iterating by NodeId is not canonical, but the factors are sorted below.
    std::vector<NodeId> merged;
    for (const auto& [base, exponent] : exponents_by_base) {
        if (exponent.is_zero()) continue;
        if (exponent.is_equal(1)) {
            merged.push_back(base);
            continue;
        }
        const NodeId power = make_power(base, make_number(exponent));
        const CanonicalNode& p = nodes_[power];
        if (p.kind == NodeKind::mul) {  // the sign of an odd power of a sum came out
            coefficient *= number(p.coefficient);
            merged.push_back(p.rest);
        } else {
            merged.push_back(power);
        }
    }
    if (coefficient.is_zero() || merged.empty()) return make_number(coefficient);
    if (coefficient.is_equal(1) && merged.size() == 1) return merged.front();
    if (!coefficient.is_equal(1)) merged.push_back(make_number(coefficient));
    std::sort(merged.begin(), merged.end(), [this](NodeId a, NodeId b) { return compare(a, b) < 0; });
    return make_composite(NodeKind::mul, std::move(merged));
}

NodeId CanonicalForm::make_sum(std::vector<NodeId> terms) {
    std::sort(terms.begin(), terms.end(), [this](NodeId a, NodeId b) { return compare_terms(a, b) < 0; });
    return make_composite(NodeKind::add, std::move(terms));
}

NodeId CanonicalForm::make_composite(NodeKind kind, std::vector<NodeId> operands) {
    CanonicalNode n;
    n.kind = kind;
    n.operands = std::move(operands);
    for (NodeId operand : n.operands) n.has_symbols = n.has_symbols || nodes_[operand].has_symbols;
    const bool leads_with_number = kind == NodeKind::mul && !n.operands.empty() &&
                                   nodes_[n.operands.front()].kind == NodeKind::number;
    const NodeId id = make(std::move(n));
    if (leads_with_number && !nodes_[id].has_coefficient) {
        const std::vector<NodeId>& factors = nodes_[id].operands;
        const NodeId coefficient = factors.front();
        const NodeId rest = factors.size() == 2
                                ? factors[1]
                                : make_composite(NodeKind::mul, {factors.begin() + 1, factors.end()});
        nodes_[id].has_coefficient = true;
        nodes_[id].coefficient = coefficient;
        nodes_[id].rest = rest;
    }
    return id;
}

NodeId CanonicalForm::make(CanonicalNode node) {
    NodeKey key{node.kind, node.name, node.operands};
    if (auto found = ids_by_structure_.find(key); found != ids_by_structure_.end()) return found->second;
    const auto id = static_cast<NodeId>(nodes_.size());
    node.rest = id;
    nodes_.push_back(std::move(node));
    ids_by_structure_.emplace(std::move(key), id);
    return id;
}

const GiNaC::numeric& CanonicalForm::number(NodeId id) const {
    return GiNaC::ex_to<GiNaC::numeric>(nodes_[id].leaf);
}

bool CanonicalForm::is_reciprocal_power(NodeId id) const {
    const CanonicalNode& n = nodes_[id];
    if (n.kind != NodeKind::power) return false;
    const NodeId exponent = n.operands[1];
    return nodes_[exponent].kind == NodeKind::number && number(exponent).is_negative();
}

int CanonicalForm::compare(NodeId a, NodeId b) const {
    if (a == b) return 0;
    const CanonicalNode& na = nodes_[a];
    const CanonicalNode& nb = nodes_[b];
    const bool a_is_number = na.kind == NodeKind::number;
    const bool b_is_number = nb.kind == NodeKind::number;
    if (a_is_number || b_is_number) {
        if (a_is_number && b_is_number) return compare_numbers(a, b);
        return a_is_number ? -1 : 1;
    }
    if (na.kind == NodeKind::power || nb.kind == NodeKind::power) {
        const NodeId base_a = na.kind == NodeKind::power ? na.operands[0] : a;
        const NodeId base_b = nb.kind == NodeKind::power ? nb.operands[0] : b;
        if (int by_base = compare(base_a, base_b)) return by_base;
        const NodeId exponent_a = na.kind == NodeKind::power ? na.operands[1] : one_;
        const NodeId exponent_b = nb.kind == NodeKind::power ? nb.operands[1] : one_;
        return compare(exponent_a, exponent_b);
    }
    return compare_non_powers(a, b);
}

int CanonicalForm::compare_numbers(NodeId a, NodeId b) const {
    // Equal values with different representations (1/2 and 0.5) still differ
    // in their exact text, which keeps the order total.
    if (int by_value = number(a).compare(number(b))) return by_value;
    return sign_of(nodes_[a].name.compare(nodes_[b].name));
}

int CanonicalForm::compare_non_powers(NodeId a, NodeId b) const {
    const CanonicalNode& na = nodes_[a];
    const CanonicalNode& nb = nodes_[b];
    if (int by_rank = rank_of(na.kind) - rank_of(nb.kind)) return sign_of(by_rank);
    if (int by_name = na.name.compare(nb.name)) return sign_of(by_name);
    const std::size_t common = std::min(na.operands.size(), nb.operands.size());
    for (std::size_t i = 0; i < common; ++i) {
        if (int by_operand = compare(na.operands[i], nb.operands[i])) return by_operand;
    }
    return sign_of(static_cast<int>(na.operands.size()) - static_cast<int>(nb.operands.size()));
}

int CanonicalForm::compare_terms(NodeId a, NodeId b) const {
    if (a == b) return 0;
    const CanonicalNode& na = nodes_[a];
    const CanonicalNode& nb = nodes_[b];
    if (na.has_symbols != nb.has_symbols) return na.has_symbols ? -1 : 1;
    if (int by_rest = compare(na.rest, nb.rest)) return by_rest;
    return compare(na.has_coefficient ? na.coefficient : one_, nb.has_coefficient ? nb.coefficient : one_);
}

}  // namespace ambc::emit
