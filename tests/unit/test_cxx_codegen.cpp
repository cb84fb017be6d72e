// emit/codegen/cxx_codegen and emit/codegen/canonical_printer: deterministic text, exact
// canonical maths, common subexpressions, constant folding, and emitted C++
// that a real compiler accepts and that computes what GiNaC computes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "emit/codegen/canonical_printer.hpp"
#include "emit/codegen/cxx_codegen.hpp"

namespace {

using ambc::emit::canonical_text;
using ambc::emit::cxx_literal;
using ambc::emit::emit_straight_line;
using ambc::emit::Output;
using GiNaC::ex;
using GiNaC::numeric;
using GiNaC::symbol;

const std::map<std::string, std::string> plain_symbols{
    {"x", "x"}, {"y", "y"}, {"z", "z"}, {"a", "a"}, {"b", "b"}, {"c", "c"}, {"d", "d"}, {"g0", "g0"}};

std::size_t count_of(const std::string& text, const std::string& what) {
    std::size_t count = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++count;
    return count;
}

std::string emit_one(const ex& value) { return emit_straight_line({{"o", value}}, plain_symbols); }

// Symbols looked up by name, created in a chosen order after `offset`
// throwaway symbols: GiNaC's internal operand order follows symbol serial
// numbers, so this changes that order without changing the maths.
class SymbolTable {
public:
    SymbolTable(const std::vector<std::string>& creation_order, int offset) {
        for (int i = 0; i < offset; ++i) throwaway_.emplace_back("unused");
        for (const std::string& name : creation_order) symbols_.emplace(name, symbol(name));
    }
    const symbol& operator[](const std::string& name) const { return symbols_.at(name); }

private:
    std::vector<symbol> throwaway_;
    std::map<std::string, symbol> symbols_;
};

// The same outputs, built in one of two operand orders.
std::vector<Output> sample_outputs(const SymbolTable& s, bool reversed) {
    const ex x = s["x"], y = s["y"], z = s["z"], g0 = s["g0"];
    const ex cos45 = GiNaC::cos(GiNaC::Pi / 4);
    const ex gap = reversed ? -x * cos45 + g0 : g0 - cos45 * x;
    const ex sum = reversed ? z + y + x : x + y + z;
    std::vector<Output> outputs;
    outputs.push_back({"o[0]", reversed ? z / (-y + x) : z * GiNaC::pow(x - y, -1)});
    outputs.push_back({"o[1]", reversed ? z * y * x - y * x * 2 : -2 * x * y + x * y * z});
    outputs.push_back({"o[2]", reversed ? GiNaC::cos(sum) * GiNaC::sin(sum) : GiNaC::sin(sum) * GiNaC::cos(sum)});
    outputs.push_back({"o[3]", GiNaC::diff(GiNaC::pow(gap, -2) * (reversed ? y - x : -x + y), GiNaC::ex_to<symbol>(x))});
    outputs.push_back({"o[4]", reversed ? GiNaC::pow(y - x, 3) + numeric(1, 1000) : numeric(1, 1000) - GiNaC::pow(x - y, 3)});
    outputs.push_back({"o[5]", reversed ? (z - x) * (y - x) : (x - y) * (x - z)});
    return outputs;
}

std::string emitted(const std::vector<Output>& outputs) { return emit_straight_line(outputs, plain_symbols); }

std::string all_canonical_text(const std::vector<Output>& outputs) {
    std::string text;
    for (const Output& output : outputs) text += canonical_text(output.value) + "\n";
    return text;
}

TEST(CxxCodegen, OutputDoesNotDependOnConstructionOrderOrSymbolObjects) {
    const SymbolTable reference_symbols({"x", "y", "z", "g0"}, 0);
    const std::vector<Output> reference = sample_outputs(reference_symbols, false);
    const std::string reference_code = emitted(reference);
    const std::string reference_text = all_canonical_text(reference);

    const std::vector<std::vector<std::string>> creation_orders{{"x", "y", "z", "g0"}, {"g0", "z", "y", "x"},
                                                                {"y", "g0", "x", "z"}};
    for (const auto& order : creation_orders) {
        for (int offset = 0; offset < 6; ++offset) {
            const SymbolTable fresh(order, offset);
            for (bool reversed : {false, true}) {
                const std::vector<Output> outputs = sample_outputs(fresh, reversed);
                EXPECT_EQ(emitted(outputs), reference_code) << "offset " << offset << " reversed " << reversed;
                EXPECT_EQ(all_canonical_text(outputs), reference_text) << "offset " << offset;
            }
        }
    }
}

TEST(CxxCodegen, SumsOfDifferentOperandOrderPrintTheSame) {
    const symbol a("a"), b("b"), c("c");
    EXPECT_EQ(emit_one(a + b + c), "    o = a + b + c;\n");
    EXPECT_EQ(emit_one(c + b + a), "    o = a + b + c;\n");
    EXPECT_EQ(canonical_text(c * b * a), "a*b*c");
}

TEST(CxxCodegen, RepeatedSubexpressionBecomesOneTemporary) {
    const symbol x("x"), y("y"), z("z");
    const ex shared = x * y + z;
    const std::string code =
        emit_straight_line({{"o[0]", GiNaC::sin(shared)}, {"o[1]", GiNaC::cos(shared)}}, plain_symbols);
    EXPECT_EQ(code,
              "    const T t0 = x * y + z;\n"
              "    o[0] = std::sin(t0);\n"
              "    o[1] = std::cos(t0);\n");
}

TEST(CxxCodegen, ProductsShareTheirPartWithoutCoefficient) {
    const symbol a("a"), b("b"), c("c"), d("d");
    const std::string code = emit_straight_line({{"o[0]", -2 * a * b + c}, {"o[1]", a * b + d}}, plain_symbols);
    EXPECT_EQ(code,
              "    const T t0 = a * b;\n"
              "    o[0] = T(-2.0) * t0 + c;\n"
              "    o[1] = t0 + d;\n");
}

TEST(CxxCodegen, TemporariesAreDefinedBeforeUseAndNumberedInOrder) {
    const symbol x("x"), y("y");
    const ex inner = x + y;
    const ex outer = GiNaC::sin(inner) * x + y;
    const std::string code = emit_straight_line(
        {{"o[0]", GiNaC::exp(outer) / inner}, {"o[1]", GiNaC::log(outer) * inner}}, plain_symbols);
    EXPECT_EQ(code,
              "    const T t0 = x + y;\n"
              "    const T t1 = x * std::sin(t0) + y;\n"
              "    o[0] = std::exp(t1) / t0;\n"
              "    o[1] = std::log(t1) * t0;\n");
}

TEST(CxxCodegen, IntegerPowersMultiplyAndNonSymbolBasesGetATemporary) {
    const symbol x("x"), y("y");
    EXPECT_EQ(emit_one(GiNaC::pow(x, 2)), "    o = x * x;\n");
    EXPECT_EQ(emit_one(GiNaC::pow(x, 4)), "    o = x * x * x * x;\n");
    EXPECT_EQ(emit_one(GiNaC::pow(x + y, 2)), "    const T t0 = x + y;\n    o = t0 * t0;\n");
    EXPECT_EQ(emit_one(GiNaC::pow(x + y, -2)), "    const T t0 = x + y;\n    o = T(1.0) / (t0 * t0);\n");
    // Higher integer powers by squaring, never std::pow.
    EXPECT_EQ(emit_one(GiNaC::pow(x, 7)), "    const T t0 = x * x * x;\n    o = t0 * t0 * x;\n");
    EXPECT_EQ(emit_one(GiNaC::pow(x, -7)),
              "    const T t0 = T(1.0) / x;\n    const T t1 = t0 * t0 * t0;\n    o = t1 * t1 * t0;\n");
    EXPECT_EQ(emit_one(GiNaC::pow(2 * x, 2)), "    o = T(4.0) * x * x;\n");
}

TEST(CxxCodegen, RootsAndGeneralPowers) {
    const symbol x("x"), y("y"), z("z");
    EXPECT_EQ(emit_one(GiNaC::sqrt(x)), "    o = std::sqrt(x);\n");
    EXPECT_EQ(emit_one(1 / GiNaC::sqrt(x)), "    o = T(1.0) / std::sqrt(x);\n");
    EXPECT_EQ(emit_one(y / GiNaC::sqrt(x)), "    o = y / std::sqrt(x);\n");
    EXPECT_EQ(emit_one(GiNaC::pow(x, numeric(1, 4))), "    o = std::pow(x, T(0.25));\n");
    EXPECT_EQ(emit_one(GiNaC::pow(x, y + z)), "    o = std::pow(x, y + z);\n");
    EXPECT_EQ(emit_one(GiNaC::pow(2, x)), "    o = std::pow(T(2.0), x);\n");
}

TEST(CxxCodegen, Parenthesisation) {
    const symbol x("x"), y("y"), z("z");
    EXPECT_EQ(emit_one(x / (y * z)), "    o = x / (y * z);\n");
    EXPECT_EQ(emit_one(-(x + y) * z), "    o = -z * (x + y);\n");
    EXPECT_EQ(emit_one(2 / (x + y)), "    o = T(2.0) / (x + y);\n");
    EXPECT_EQ(emit_one(-1 / x), "    o = T(-1.0) / x;\n");
    EXPECT_EQ(emit_one(x - 2 * y * z), "    o = x - T(2.0) * y * z;\n");
    EXPECT_EQ(emit_one(-x * y - z), "    o = -x * y - z;\n");  // terms in index order
    EXPECT_EQ(emit_one(GiNaC::sqrt(2 * x + y)), "    o = std::sqrt(T(2.0) * x + y);\n");
    EXPECT_EQ(emit_one(GiNaC::sin(-x * y)), "    o = std::sin(-x * y);\n");
    EXPECT_EQ(emit_one(1 / (1 + 1 / (1 + x))), "    o = T(1.0) / (T(1.0) / (x + T(1.0)) + T(1.0));\n");
}

TEST(CxxCodegen, ConstantSubexpressionsFoldToOneLiteral) {
    const symbol x("x");
    const std::string scaled = emit_one(GiNaC::Pi * GiNaC::sqrt(ex(2)) * x);
    EXPECT_EQ(scaled, "    o = T(" + cxx_literal(std::numbers::pi * std::sqrt(2.0)) + ") * x;\n");
    EXPECT_EQ(count_of(scaled, "T("), 1u);

    const std::string constant = emit_one(GiNaC::cos(numeric(7, 18) * GiNaC::Pi) + numeric(1, 5) * GiNaC::sqrt(ex(5)));
    EXPECT_EQ(count_of(constant, "T("), 1u) << constant;
    const std::string literal = constant.substr(constant.find("T(") + 2);
    // Folded at 30 digits, so within rounding of the true value, where double
    // arithmetic may be an ulp further off.
    EXPECT_NEAR(std::stod(literal), std::cos(7 * std::numbers::pi / 18) + std::sqrt(5.0) / 5, 2.3e-16);
}

TEST(CxxCodegen, ZeroAndIntegerValuedLiterals) {
    const symbol x("x");
    EXPECT_EQ(emit_one(ex(0)), "    o = T(0.0);\n");
    EXPECT_EQ(emit_one(x - x), "    o = T(0.0);\n");
    EXPECT_EQ(emit_one(2 * x), "    o = T(2.0) * x;\n");
    EXPECT_EQ(emit_one(x + 3), "    o = x + T(3.0);\n");
    EXPECT_EQ(emit_one(x - 3), "    o = x - T(3.0);\n");
}

TEST(CxxCodegen, OptionsAndSymbolText) {
    const symbol x("x"), y("y");
    ambc::emit::CodegenOptions options;
    options.scalar = "double";
    options.indent = "  ";
    options.temp_prefix = "tmp";
    const std::string code = emit_straight_line({{"force[0]", GiNaC::pow(x + y, 2) / 2}},
                                                {{"x", "position[0]"}, {"y", "position[1]"}}, options);
    EXPECT_EQ(code,
              "  const double tmp0 = position[0] + position[1];\n"
              "  force[0] = double(0.5) * tmp0 * tmp0;\n");
}

// Issue 17: a division costs several multiplications, so each divisor is
// divided once and its reciprocal multiplied wherever it is read, powers of
// it included; a reciprocal read once stays a division.
TEST(CxxCodegen, EachDivisorIsDividedOnce) {
    const symbol a("a"), b("b"), c("c"), d("d"), x("x"), y("y");
    const ex g = a + b;
    const std::string code = emit_straight_line(
        {{"o[0]", x / g + y * GiNaC::pow(g, -2)}, {"o[1]", GiNaC::pow(g, -1)}, {"o[2]", x / (a - b)}}, plain_symbols);
    EXPECT_EQ(count_of(code, "/"), 2u) << code;
    EXPECT_NE(code.find("const T t1 = T(1.0) / t0;"), std::string::npos) << code;
    EXPECT_NE(code.find("o[1] = t1;"), std::string::npos) << code;
    EXPECT_NE(code.find("o[2] = x / (a - b);"), std::string::npos) << code;
    // A sum divided: the reciprocal first, so the division overlaps the sum.
    EXPECT_EQ(emit_one((a + b) / (c + d)), "    const T t0 = T(1.0) / (c + d);\n    o = (a + b) * t0;\n");
}

TEST(CxxCodegen, EqualCoefficientsShareOneMultiplication) {
    const symbol a("a"), b("b"), c("c"), d("d");
    EXPECT_EQ(emit_one(3 * a - 3 * b + 3 * c), "    o = T(3.0) * (a - b + c);\n");
    EXPECT_EQ(emit_one(-3 * a + 3 * b + 2 * c - 2 * d), "    o = T(-3.0) * (a - b) + T(2.0) * (c - d);\n");
}

// A bound name is computed once however many outputs read it, and GiNaC never
// expands it into them; symbols_read reports the inputs the code reads.
TEST(CxxCodegen, BindingsAreComputedOnceAndReportTheirReads) {
    const symbol x("x"), y("y"), z("z"), u("u");
    std::set<std::string> read;
    const std::vector<ambc::emit::Binding> bindings{{"u", x + y}};
    const std::string code = ambc::emit::emit_straight_line(
        bindings, {{"o[0]", GiNaC::pow(u, 2) * 2}, {"o[1]", GiNaC::sin(u) + 1}}, plain_symbols, {}, &read);
    EXPECT_EQ(code,
              "    const T t0 = x + y;\n"
              "    o[0] = T(2.0) * t0 * t0;\n"
              "    o[1] = std::sin(t0) + T(1.0);\n");
    EXPECT_EQ(read, (std::set<std::string>{"x", "y"}));
    const std::vector<ambc::emit::Binding> twice{{"u", x}, {"u", y}};
    EXPECT_THROW(ambc::emit::emit_straight_line(twice, {{"o", ex(u)}}, plain_symbols), std::invalid_argument);
    static_cast<void>(z);
}

// Twelve currents c0..c11 printed as currents[k], in index order.
struct TwelveCurrents {
    std::vector<symbol> c;
    std::map<std::string, std::string> names;
    ambc::emit::CodegenOptions options;
    TwelveCurrents() {
        for (int k = 0; k < 12; ++k) {
            const std::string index = std::to_string(k), name = std::string("c").append(index);
            c.emplace_back(name);
            names[name] = std::string("currents[").append(index).append("]");
            options.symbol_order.push_back(name);
        }
    }
};

// Issue 15: a sum's terms in index order, statements wrapped near 100 columns.
TEST(CxxCodegen, TermsInIndexOrderAndLongSumsWrapped) {
    const TwelveCurrents twelve;
    const auto& [c, names, options] = twelve;
    ex sum = 0;
    for (int k = 11; k >= 0; --k) sum += numeric(k + 2) * c[static_cast<std::size_t>(k)];
    const std::string code = ambc::emit::emit_straight_line({}, {{"result[0]", sum}}, names, options);
    EXPECT_EQ(code,
              "    result[0] = T(2.0) * currents[0] + T(3.0) * currents[1] + T(4.0) * currents[2]\n"
              "        + T(5.0) * currents[3] + T(6.0) * currents[4] + T(7.0) * currents[5] + T(8.0) * currents[6]\n"
              "        + T(9.0) * currents[7] + T(10.0) * currents[8] + T(11.0) * currents[9]\n"
              "        + T(12.0) * currents[10] + T(13.0) * currents[11];\n");
}

// A sum inside a product too long for a line is broken inside its
// parentheses as well (radial16_series' energy() was one 1,770-column line).
TEST(CxxCodegen, LongSumInsideAProductWrapped) {
    const TwelveCurrents twelve;
    const auto& [c, names, options] = twelve;
    ex sum = 0;
    for (int k = 0; k < 12; ++k) sum += numeric(k + 2) * c[static_cast<std::size_t>(k)];
    const std::string code = ambc::emit::emit_straight_line({}, {{"result[0]", c[0] * sum}}, names, options);
    std::size_t longest = 0, lines = 0;
    for (std::size_t begin = 0; begin < code.size();) {
        const std::size_t end = code.find('\n', begin);
        longest = std::max(longest, end - begin);
        ++lines;
        begin = end + 1;
    }
    EXPECT_LE(longest, 120u) << code;
    EXPECT_GE(lines, 2u) << code;
    std::string joined;  // the same statement once the breaks are undone
    for (std::size_t i = 0; i < code.size(); ++i) {
        if (code.compare(i, 9, "\n        ") == 0) {
            joined += ' ';
            i += 8;
        } else {
            joined += code[i];
        }
    }
    EXPECT_EQ(joined, "    result[0] = currents[0] * (T(2.0) * currents[0] + T(3.0) * currents[1] + T(4.0) * currents[2] + "
                      "T(5.0) * currents[3] + T(6.0) * currents[4] + T(7.0) * currents[5] + T(8.0) * currents[6] + "
                      "T(9.0) * currents[7] + T(10.0) * currents[8] + T(11.0) * currents[9] + T(12.0) * currents[10] + "
                      "T(13.0) * currents[11]);\n")
        << code;
}

TEST(CxxCodegen, UnsupportedInputThrows) {
    const symbol x("x"), unknown("unknown");
    EXPECT_THROW(emit_one(x + unknown), std::invalid_argument);
    EXPECT_THROW(emit_one(GiNaC::tgamma(x)), std::invalid_argument);
    EXPECT_THROW(emit_one(GiNaC::sqrt(ex(-2)) * x), std::invalid_argument);
    EXPECT_THROW(emit_one(GiNaC::lst{x}), std::invalid_argument);
}

TEST(CxxCodegen, RestoresGiNaCDigits) {
    const symbol x("x");
    const long before = GiNaC::Digits;
    emit_one(GiNaC::Pi * x);
    EXPECT_EQ(static_cast<long>(GiNaC::Digits), before);
}

TEST(CxxLiteral, ShortestRoundTripAlwaysFloatingPoint) {
    EXPECT_EQ(cxx_literal(2.0), "2.0");
    EXPECT_EQ(cxx_literal(-3.0), "-3.0");
    EXPECT_EQ(cxx_literal(0.0), "0.0");
    EXPECT_EQ(cxx_literal(0.5), "0.5");
    EXPECT_EQ(cxx_literal(0.1), "0.1");
    EXPECT_EQ(cxx_literal(1e-7), "1e-07");
    EXPECT_EQ(cxx_literal(1e22), "1e+22");
    EXPECT_EQ(cxx_literal(123456789.0), "123456789.0");
    for (double value : {1.0 / 3.0, std::numbers::pi, -2.5e-300, 6.02214076e23, std::numeric_limits<double>::denorm_min()}) {
        EXPECT_EQ(std::strtod(cxx_literal(value).c_str(), nullptr), value);
    }
    EXPECT_THROW(cxx_literal(std::numeric_limits<double>::infinity()), std::invalid_argument);
    EXPECT_THROW(cxx_literal(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

// A model with the sharing of a real bearing: forces summed over 32 poles,
// every term containing the same 32-term sum, and their derivatives.
std::vector<Output> pole_outputs(const symbol& x, const symbol& y, const symbol& g0) {
    constexpr int poles = 32;
    std::vector<ex> gaps;
    for (int k = 0; k < poles; ++k) {
        const ex angle = numeric(2 * k, poles) * GiNaC::Pi;
        gaps.push_back(g0 - x * GiNaC::cos(angle) - y * GiNaC::sin(angle));
    }
    ex shared = 0;
    for (const ex& gap : gaps) shared += 1 / gap;
    ex force_x = 0;
    ex force_y = 0;
    for (int k = 0; k < poles; ++k) {
        const ex angle = numeric(2 * k, poles) * GiNaC::Pi;
        force_x += GiNaC::cos(angle) * shared / GiNaC::pow(gaps[k], 2);
        force_y += GiNaC::sin(angle) * shared / GiNaC::pow(gaps[k], 2);
    }
    return {{"f[0]", force_x},
            {"f[1]", force_y},
            {"k[0]", force_x.diff(x)},
            {"k[1]", force_x.diff(y)},
            {"k[2]", force_y.diff(x)},
            {"k[3]", force_y.diff(y)}};
}

TEST(CxxCodegen, SharedPoleSumsAndTheirDerivativesStaySmall) {
    const symbol x("x"), y("y"), g0("g0");
    const std::vector<Output> outputs = pole_outputs(x, y, g0);
    const std::string code = emitted(outputs);
    const std::size_t lines = count_of(code, ";\n");  // statements: long ones wrap
    // Without sharing the six outputs would repeat the 32-term sum, and its
    // derivative, in every one of their 32 terms.
    EXPECT_LT(lines, 400u);
    EXPECT_LT(code.size(), 40000u);
    EXPECT_EQ(lines - count_of(code, "const T t"), outputs.size());
    EXPECT_EQ(emitted(pole_outputs(x, y, g0)), code);
}

// ---------------------------------------------------------------------------
// The emitted code, compiled with the warnings a controller build uses and run
// in double and float, against GiNaC's own evaluation.

struct Point {
    double x = 0.75, y = 1.3125, z = 0.40625, g0 = 2.5;  // exact in binary
};

std::vector<ex> numeric_test_expressions(const symbol& x, const symbol& y, const symbol& z) {
    using namespace GiNaC;
    return {
        numeric(1, 1000) - x * cos(Pi / 4) + pow(x, 2) * y / 3,
        sqrt(x * x + y * y),
        1 / sqrt(x * x + y * y + z * z),
        pow(x + y, -2) + pow(x - z, 3),
        pow(x, 5) - pow(y, -5) + pow(x, numeric(1, 3)) + pow(x, y) + pow(x, -y),
        exp(-x) * sin(y) / (cos(z) * x + 1),
        atan(x / y) + log(1 + x * x) - tanh(x - y) + atan2(y, x),
        abs(z - y) * tan(x),
        -(x + y) * z + x / (y * z) - 2 / (x + y),
        Pi * x * y / (z + 1) + sqrt(ex(2)),
        1 / (1 + 1 / (1 + x)),
        (x + y) / (x - z) - x / (y / z),
        pow(2 * x, numeric(1, 2)) + pow(x * y, numeric(-3, 2)),
        -pow(x + y, 2) - z,
        diff(sin(x * y) / (1 + x * x), x),
        Pi / 4 + sqrt(ex(3)),
        ex(0),
        pow(2, x) * pow(numeric(1, 3), y),
        x * y - 2 * x * y * z + pow(x * y, 2),
        pow(x - y, -1) - pow(y - x, -3),
        cos(numeric(7, 18) * Pi) * x + numeric(1, 5) * sqrt(ex(5)) * y,
        sinh(x) + cosh(y) + asin(z) + acos(z) + sqrt(x) * x,
        pow(x - y, 4) / pow(z, 3) - pow(x * z - y, -4),
    };
}

double reference_value(const ex& value, const std::map<std::string, double>& at, const GiNaC::lst& symbols) {
    GiNaC::lst substitutions;
    for (const ex& s : symbols) {
        const double v = at.at(GiNaC::ex_to<symbol>(s).get_name());
        substitutions.append(s == numeric(static_cast<long>(std::ldexp(v, 10)), 1024));
    }
    return GiNaC::ex_to<numeric>(value.subs(substitutions).evalf()).to_double();
}

TEST(CxxCodegen, EmittedCodeCompilesAndComputesTheExpressions) {
    const symbol x("x"), y("y"), z("z"), g0("g0");
    std::vector<Output> outputs;
    for (const ex& e : numeric_test_expressions(x, y, z)) {
        outputs.push_back({"out[" + std::to_string(outputs.size()) + "]", e});
    }
    for (const Output& pole : pole_outputs(x, y, g0)) {
        outputs.push_back({"out[" + std::to_string(outputs.size()) + "]", pole.value});
    }
    const std::string body = emit_straight_line(outputs, plain_symbols);

    const std::filesystem::path dir =
        std::filesystem::path(testing::TempDir()) / ("ambc_codegen_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const Point p;
    {
        std::ofstream source(dir / "generated.cpp");
        source << "#include <cmath>\n#include <cstdio>\n\n"
               << "template <typename T>\nvoid evaluate(const T x, const T y, const T z, const T g0, T* out) {\n"
               << body << "}\n\n"
               << "int main() {\n"
               << "    constexpr int n = " << outputs.size() << ";\n"
               << "    double d[n];\n    float f[n];\n"
               << "    evaluate<double>(" << p.x << ", " << p.y << ", " << p.z << ", " << p.g0 << ", d);\n"
               << "    evaluate<float>(" << p.x << "f, " << p.y << "f, " << p.z << "f, " << p.g0 << "f, f);\n"
               << "    for (int i = 0; i < n; ++i) std::printf(\"%.17g %.9g\\n\", d[i], static_cast<double>(f[i]));\n"
               << "}\n";
    }
    const char* compiler = std::getenv("CXX");
    const std::string command = std::string(compiler != nullptr && *compiler != '\0' ? compiler : "g++") +
                                " -std=c++20 -Wall -Wextra -Werror -pedantic -Wdouble-promotion -O1 " +
                                (dir / "generated.cpp").string() + " -o " + (dir / "generated").string() + " 2> " +
                                (dir / "compile.log").string() + " && " + (dir / "generated").string() + " > " +
                                (dir / "values.txt").string();
    const int status = std::system(command.c_str());
    std::ifstream log(dir / "compile.log");
    const std::string log_text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    ASSERT_EQ(status, 0) << command << "\n" << log_text;

    std::ifstream values(dir / "values.txt");
    const std::map<std::string, double> at{{"x", p.x}, {"y", p.y}, {"z", p.z}, {"g0", p.g0}};
    const GiNaC::lst symbols{x, y, z, g0};
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        double as_double = 0.0;
        double as_float = 0.0;
        ASSERT_TRUE(values >> as_double >> as_float) << "missing value " << i;
        const double expected = reference_value(outputs[i].value, at, symbols);
        SCOPED_TRACE("output " + std::to_string(i) + ": " + canonical_text(outputs[i].value).substr(0, 200));
        if (expected == 0.0) {
            EXPECT_EQ(as_double, 0.0);
            EXPECT_EQ(as_float, 0.0);
            continue;
        }
        EXPECT_NEAR(as_double, expected, 1e-12 * std::abs(expected));
        EXPECT_NEAR(as_float, expected, 1e-5 * std::abs(expected));
    }
    std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------

TEST(CanonicalText, ExactReadableMaths) {
    const symbol x("x"), y("y"), z("z");
    using namespace GiNaC;
    EXPECT_EQ(canonical_text(numeric(1, 1000) - x * cos(Pi / 4)), "-1/2*sqrt(2)*x + 1/1000");
    EXPECT_EQ(canonical_text(cos(numeric(7, 18) * Pi)), "cos(7/18*pi)");
    EXPECT_EQ(canonical_text(numeric(1, 5) * sqrt(ex(5))), "1/5*sqrt(5)");
    EXPECT_EQ(canonical_text(Pi * sqrt(ex(2))), "sqrt(2)*pi");
    EXPECT_EQ(canonical_text(pow(x, 2) * y / 3 + 2 * x * y - pow(y, 2) + numeric(1, 1000)),
              "-y^2 + 2*x*y + 1/3*x^2*y + 1/1000");
    EXPECT_EQ(canonical_text(x / (y * z)), "x/(y*z)");
    EXPECT_EQ(canonical_text(numeric(3, 2) * x / y), "3*x/(2*y)");
    EXPECT_EQ(canonical_text(1 / sqrt(x * x + y * y)), "1/sqrt(x^2 + y^2)");
    EXPECT_EQ(canonical_text(pow(x + y, -2)), "1/(x + y)^2");
    EXPECT_EQ(canonical_text(pow(x, y + 1)), "x^(y + 1)");
    EXPECT_EQ(canonical_text(pow(numeric(1, 2), x)), "(1/2)^x");
    EXPECT_EQ(canonical_text(pow(x, numeric(1, 3))), "x^(1/3)");
    EXPECT_EQ(canonical_text(pow(x * x + 1, numeric(3, 2))), "(x^2 + 1)^(3/2)");
    EXPECT_EQ(canonical_text(-(x + y) * z), "-z*(x + y)");
    EXPECT_EQ(canonical_text(sin(x) * exp(-y)), "exp(-y)*sin(x)");
    EXPECT_EQ(canonical_text(x + x * y + pow(x, 2) + 7), "x + x^2 + x*y + 7");
}

TEST(CanonicalText, SignOfASumInADenominatorIsCanonical) {
    // GiNaC picks the sign of (x - y)^(-1) by its address-dependent term order.
    for (int offset = 0; offset < 4; ++offset) {
        const SymbolTable s({"y", "x"}, offset);
        EXPECT_EQ(canonical_text(1 / (s["x"] - s["y"])), "1/(x - y)");
        EXPECT_EQ(canonical_text(1 / (s["y"] - s["x"])), "-1/(x - y)");
        EXPECT_EQ(canonical_text((s["y"] - s["x"]) * (s["x"] - s["y"])), "-(x - y)^2");
    }
}

}  // namespace
