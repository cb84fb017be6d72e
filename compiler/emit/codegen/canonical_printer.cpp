#include "emit/codegen/canonical_printer.hpp"

#include <sstream>
#include <vector>

#include "emit/codegen/canonical_order.hpp"

namespace ambc::emit {

namespace {

// How tightly a piece of text binds; a parent wraps a child in parentheses
// when the child binds less tightly than the parent's position requires.
enum class Precedence { sum, negation, product, power, atom };

struct Text {
    std::string text;
    Precedence precedence;
};

std::string wrapped(const Text& t, Precedence required) {
    return t.precedence < required ? "(" + t.text + ")" : t.text;
}

Text number_text(const GiNaC::numeric& value) {
    std::ostringstream out;
    out << GiNaC::ex(value);
    if (!value.is_real()) return {"(" + out.str() + ")", Precedence::atom};
    if (value.is_negative()) return {out.str(), Precedence::negation};
    // A fraction p/q reads as a division: it needs parentheses as a base or exponent.
    if (value.is_rational() && !value.is_integer()) return {out.str(), Precedence::product};
    return {out.str(), Precedence::atom};
}

class Printer {
public:
    explicit Printer(const CanonicalForm& form) : form_(form) {}

    Text print(NodeId id) const {
        const CanonicalNode& n = form_.node(id);
        switch (n.kind) {
            case NodeKind::number: return number_text(form_.number(id));
            case NodeKind::constant: return {n.name == "Pi" ? "pi" : n.name, Precedence::atom};
            case NodeKind::symbol: return {n.name, Precedence::atom};
            case NodeKind::function: return function_text(n);
            case NodeKind::power: return power_text(n);
            case NodeKind::mul: return product_text(id, false);
            case NodeKind::add: return sum_text(n);
        }
        return {};
    }

private:
    Text function_text(const CanonicalNode& n) const {
        std::string text = n.name + "(";
        for (std::size_t i = 0; i < n.operands.size(); ++i) {
            if (i > 0) text += ", ";
            text += print(n.operands[i]).text;
        }
        return {text + ")", Precedence::atom};
    }

    Text power_text(const CanonicalNode& n) const {
        const NodeId base = n.operands[0];
        const NodeId exponent = n.operands[1];
        if (form_.node(exponent).kind != NodeKind::number) {
            return {wrapped(print(base), Precedence::atom) + "^" + wrapped(print(exponent), Precedence::atom),
                    Precedence::power};
        }
        const GiNaC::numeric& value = form_.number(exponent);
        if (value.is_negative()) {
            return {"1/" + wrapped(raised(base, -value), Precedence::power), Precedence::product};
        }
        return raised(base, value);
    }

    // base^exponent for a number exponent that is not negative.
    Text raised(NodeId base, const GiNaC::numeric& exponent) const {
        if (exponent.is_equal(1)) return print(base);
        if (exponent.is_equal(GiNaC::numeric(1, 2))) return {"sqrt(" + print(base).text + ")", Precedence::atom};
        return {wrapped(print(base), Precedence::atom) + "^" + wrapped(number_text(exponent), Precedence::atom),
                Precedence::power};
    }

    // negate: print -(the product), so a sum can show its terms' signs as " - ".
    Text product_text(NodeId id, bool negate) const {
        const CanonicalNode& n = form_.node(id);
        GiNaC::numeric coefficient = n.has_coefficient ? form_.number(n.coefficient) : GiNaC::numeric(1);
        if (negate) coefficient = -coefficient;

        std::vector<Text> numerator;
        std::vector<Text> denominator;
        for (NodeId factor : n.operands) {
            if (n.has_coefficient && factor == n.coefficient) continue;
            if (form_.is_reciprocal_power(factor)) {
                const CanonicalNode& reciprocal = form_.node(factor);
                denominator.push_back(raised(reciprocal.operands[0], -form_.number(reciprocal.operands[1])));
            } else {
                numerator.push_back(print(factor));
            }
        }

        const bool negative = coefficient.is_real() && coefficient.is_negative();
        const GiNaC::numeric magnitude = negative ? -coefficient : coefficient;
        if (!magnitude.is_equal(1)) {
            // With a denominator present, 3/2*x/y would read badly: fold the
            // fraction into both halves, 3*x/(2*y).
            if (!denominator.empty() && magnitude.is_rational() && !magnitude.is_integer()) {
                if (!magnitude.numer().is_equal(1)) numerator.insert(numerator.begin(), number_text(magnitude.numer()));
                denominator.insert(denominator.begin(), number_text(magnitude.denom()));
            } else {
                numerator.insert(numerator.begin(), number_text(magnitude));
            }
        }

        std::string text = negative ? "-" : "";
        if (numerator.empty()) text += "1";
        for (std::size_t i = 0; i < numerator.size(); ++i) {
            if (i > 0) text += "*";
            text += wrapped(numerator[i], Precedence::product);
        }
        if (denominator.size() == 1) {
            text += "/" + wrapped(denominator.front(), Precedence::power);
        } else if (!denominator.empty()) {
            text += "/(";
            for (std::size_t i = 0; i < denominator.size(); ++i) {
                if (i > 0) text += "*";
                text += wrapped(denominator[i], Precedence::product);
            }
            text += ")";
        }
        return {text, negative ? Precedence::negation : Precedence::product};
    }

    Text sum_text(const CanonicalNode& n) const {
        std::string text;
        bool first = true;
        for (NodeId term : n.operands) {
            const CanonicalNode& t = form_.node(term);
            bool negative = false;
            Text magnitude;
            if (t.kind == NodeKind::number && form_.number(term).is_negative()) {
                negative = true;
                magnitude = number_text(-form_.number(term));
            } else if (t.has_coefficient && form_.number(t.coefficient).is_negative()) {
                negative = true;
                magnitude = product_text(term, true);
            } else {
                magnitude = print(term);
            }
            if (first) {
                text += negative ? "-" : "";
            } else {
                text += negative ? " - " : " + ";
            }
            text += wrapped(magnitude, Precedence::product);
            first = false;
        }
        return {text, Precedence::sum};
    }

    const CanonicalForm& form_;
};

}  // namespace

std::string canonical_text(const GiNaC::ex& e) {
    CanonicalForm form;
    const NodeId root = form.intern(e);
    return Printer(form).print(root).text;
}

}  // namespace ambc::emit
