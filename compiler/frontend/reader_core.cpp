// The reader core: positions, fields, diagnostics, expressions and the one
// integer reader every section of a spec uses (reader_core.hpp).
#include "frontend/reader_core.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include "ir/constant_value.hpp"

namespace ambc::spec::detail {

const std::set<std::string_view>& standard_macros() {
    static const std::set<std::string_view> names = {
#include "frontend/standard_macros.inc"
    };
    return names;
}

// Names the runtime (runtime/include/ambc/) declares in namespace ambc: a spec
// called one of them would put `namespace ambc::<name>` over it. Found at
// build time by the compiler in the runtime headers (cmake/runtime_names.cmake);
// tests/runtime_names_check.cmake holds ambc to refusing each.
const std::set<std::string_view>& runtime_names() {
    static const std::set<std::string_view> names = {
#include "runtime_names.inc"
    };
    return names;
}

bool is_identifier(std::string_view s) {
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
    return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Spec names become C++ names in the generated header.
bool is_cpp_keyword(std::string_view s) {
    static const std::set<std::string_view> keywords = {
        "alignas",   "alignof",    "and",          "and_eq",       "asm",         "auto",      "bitand",
        "bitor",     "bool",       "break",        "case",         "catch",       "char",      "char8_t",
        "char16_t",  "char32_t",   "class",        "compl",        "concept",     "const",     "consteval",
        "constexpr", "constinit",  "const_cast",   "continue",     "co_await",    "co_return", "co_yield",
        "decltype",  "default",    "delete",       "do",           "double",      "dynamic_cast", "else",
        "enum",      "explicit",   "export",       "extern",       "false",       "float",     "for",
        "friend",    "goto",       "if",           "inline",       "int",         "long",      "mutable",
        "namespace", "new",        "noexcept",     "not",          "not_eq",      "nullptr",   "operator",
        "or",        "or_eq",      "private",      "protected",    "public",      "register",  "reinterpret_cast",
        "requires",  "return",     "short",        "signed",       "sizeof",      "static",    "static_assert",
        "static_cast", "struct",   "switch",       "template",     "this",        "thread_local", "throw",
        "true",      "try",        "typedef",      "typeid",       "typename",    "union",     "unsigned",
        "using",     "virtual",    "void",         "volatile",     "wchar_t",     "while",     "xor",
        "xor_eq"};
    return keywords.count(s) != 0;
}

// Names a parameter or dof may not take, because expressions already give them a meaning.
bool is_reserved_name(const std::string& s) {
    if (s == "theta" || builtin_constants().count(s) != 0) return true;
    const auto& functions = builtin_functions();
    return std::find(functions.begin(), functions.end(), s) != functions.end();
}

std::string kind_of(const YAML::Node& node) {
    switch (node.Type()) {
        case YAML::NodeType::Scalar: return "a scalar";
        case YAML::NodeType::Sequence: return "a list";
        case YAML::NodeType::Map: return "a map";
        default: return "nothing";
    }
}

bool is_valid_utf8(std::string_view s) {
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        std::size_t extra = 0;
        unsigned long code = 0;
        if (c < 0x80) { ++i; continue; }
        if ((c & 0xE0) == 0xC0) { extra = 1; code = c & 0x1F; }
        else if ((c & 0xF0) == 0xE0) { extra = 2; code = c & 0x0F; }
        else if ((c & 0xF8) == 0xF0) { extra = 3; code = c & 0x07; }
        else return false;
        if (i + extra >= s.size()) return false;  // truncated sequence
        for (std::size_t k = 1; k <= extra; ++k) {
            const auto cc = static_cast<unsigned char>(s[i + k]);
            if ((cc & 0xC0) != 0x80) return false;
            code = (code << 6) | (cc & 0x3F);
        }
        // Overlong forms, surrogates and values past U+10FFFF are not UTF-8.
        static const unsigned long smallest[] = {0, 0x80, 0x800, 0x10000};
        if (code < smallest[extra] || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) return false;
        i += extra + 1;
    }
    return true;
}

std::string format_g(double value) { return fmt::format("{:g}", value); }

// The value of a constant as every later stage sees it (ir/constant_value.hpp);
// nullopt when it is not a real number a double holds.
std::optional<double> real_value(const ex& e) {
    const ir::ConstantValue value = ir::evaluate_constant(e);
    if (value.status != ir::ConstantStatus::real) return std::nullopt;
    return value.value;
}

std::string unreliable_message(const std::string& what) {
    return what + " cannot be evaluated reliably: its value changes with the precision of the arithmetic (tried up to " +
           std::to_string(ir::max_digits) + " digits)";
}

bool has_symbols(const ex& e) { return !free_symbols(e).empty(); }

SpecReader::SpecReader(const std::string& text, std::string file_name) : file_(std::move(file_name)) {
    std::string line;
    std::istringstream in(text);
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        lines_.push_back(line);
    }
    source_ = text;
}

namespace {

// What the documents after the first hold, read as events (no nodes built):
// where the second document's first content is, if it has any, and where the
// parser stopped moving on, if it did.
struct DocumentScan {
    std::optional<YAML::Mark> second_content;
    std::optional<YAML::Mark> stuck;
};

class DocumentScanner final : public YAML::EventHandler {
public:
    std::size_t documents = 0;
    std::optional<YAML::Mark> start, content;
    void OnDocumentStart(const YAML::Mark& mark) override {
        ++documents;
        start = mark;
        content.reset();
    }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { note(mark); }
    void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override { note(mark); }
    void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
        note(mark);
    }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
        note(mark);
    }
    void OnMapEnd() override {}

private:
    void note(const YAML::Mark& mark) {
        if (!content) content = mark;
    }
};

DocumentScan scan_documents(const std::string& source) {
    std::istringstream stream(source);
    YAML::Parser parser(stream);
    DocumentScanner scanner;
    DocumentScan scan;
    std::optional<int> previous_start;
    while (parser.HandleNextDocument(scanner)) {
        if (scanner.start && previous_start && scanner.start->pos == *previous_start) {
            scan.stuck = scanner.start;
            break;
        }
        if (scanner.start) previous_start = scanner.start->pos;
        if (scanner.documents >= 2 && scanner.content) {
            scan.second_content = scanner.content;
            break;
        }
    }
    return scan;
}

}  // namespace

ir::Actuator SpecReader::read() {
    actuator_.spec_file = file_;
    actuator_.spec_basename = std::filesystem::path(file_).filename().string();

    YAML::Node root;
    try {
        root = YAML::Load(source_);
        // `---` starts a second spec that would otherwise be ignored
        // without a word; an empty one after the first is harmless.
        // (Not YAML::LoadAll: yaml-cpp 0.7's loops forever on a stray flow
        // indicator, `, y]`, making empty documents without moving on.)
        const DocumentScan scan = scan_documents(source_);
        if (scan.stuck) throw SpecError(at(*scan.stuck), "YAML: cannot read on from here (a stray ',', ']' or '}'?)");
        if (scan.second_content)
            throw SpecError(at(*scan.second_content),
                            "a second YAML document: a spec file holds one spec (remove the '---' before it "
                            "or split the file)");
    } catch (const YAML::Exception& e) {
        // An unclosed quote swallows the rest of the file, and yaml-cpp
        // then reports the end of the file: say where the string began.
        if (const auto quote = unclosed_quote())
            throw SpecError(*quote, "YAML: unclosed quote: the string that starts here never ends (" + e.msg + ")");
        throw SpecError(at(e.mark), "YAML: " + e.msg);
    }
    // yaml-cpp accepts a quoted scalar that runs to the end of the file
    // (`name: "radial8` followed by the whole spec).
    if (const auto quote = unclosed_quote_in(root))
        throw SpecError(*quote, "YAML: unclosed quote: the string that starts here never ends");
    if (root.IsNull()) {
        error(SourceLocation{file_, 1, 1}, "missing required key 'name'");
    } else if (!root.IsMap()) {
        error(location(root), "expected a map of spec keys, got " + kind_of(root));
    } else {
        read_spec(root);
    }
    finish();
    return std::move(actuator_);
}

SourceLocation SpecReader::at(const YAML::Mark& mark) const {
    if (mark.is_null() || mark.line < 0) return SourceLocation{file_, 0, 0};
    return SourceLocation{file_, mark.line + 1, mark.column + 1};
}

bool SpecReader::is_quoted(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (!node.IsScalar() || mark.line < 0 || mark.line >= static_cast<int>(lines_.size())) return false;
    const std::string& line = lines_[mark.line];
    if (mark.column < 0 || mark.column >= static_cast<int>(line.size())) return false;
    return line[mark.column] == '"' || line[mark.column] == '\'';
}

// For a scalar: its first character, inside the quotes if it has any.
SourceLocation SpecReader::location(const YAML::Node& node) const {
    SourceLocation where = at(node.Mark());
    if (is_quoted(node)) ++where.column;
    return where;
}

// A missing value has no position of its own that means anything, so
// point at its key.
SourceLocation SpecReader::location(const Field& field) const {
    return field.value.IsNull() ? location(field.key_node) : location(field.value);
}

void SpecReader::error(SourceLocation where, std::string message) {
    diagnostics_.push_back(Diagnostic{std::move(where), std::move(message)});
}

void SpecReader::finish() {
    std::stable_sort(diagnostics_.begin(), diagnostics_.end(), [](const Diagnostic& a, const Diagnostic& b) {
        return std::tie(a.where.line, a.where.column) < std::tie(b.where.line, b.where.column);
    });
    // A shared default or ring key is evaluated once per pole; say each problem once.
    std::set<std::tuple<int, int, std::string>> seen;
    std::vector<Diagnostic> unique;
    for (auto& d : diagnostics_)
        if (seen.emplace(d.where.line, d.where.column, d.message).second) unique.push_back(std::move(d));
    if (!unique.empty()) throw SpecError(std::move(unique));
}

std::size_t SpecReader::offset_of(int line, int column) const {
    std::size_t offset = 0;
    for (int l = 0; l < line && l < static_cast<int>(lines_.size()); ++l) {
        offset = source_.find('\n', offset);
        if (offset == std::string::npos) return source_.size();
        ++offset;
    }
    return offset + static_cast<std::size_t>(std::max(column, 0));
}

// Whether the quoted scalar opening at `offset` (at its quote) closes.
bool SpecReader::quote_closes(std::size_t offset) const {
    const char quote = source_[offset];
    for (std::size_t i = offset + 1; i < source_.size(); ++i) {
        if (quote == '"' && source_[i] == '\\') {
            ++i;  // an escape: the next character is never the end
            continue;
        }
        if (source_[i] != quote) continue;
        if (quote == '\'' && i + 1 < source_.size() && source_[i + 1] == '\'') {
            ++i;  // '' is a quote inside a single-quoted string
            continue;
        }
        return true;
    }
    return false;
}

SourceLocation SpecReader::position_of(std::size_t offset) const {
    int line = 1, column = 1;
    for (std::size_t i = 0; i < offset && i < source_.size(); ++i) {
        if (source_[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return SourceLocation{file_, line, column};
}

// The first quoted scalar under `node` that reaches the end of the file.
std::optional<SourceLocation> SpecReader::unclosed_quote_in(const YAML::Node& node) const {
    if (node.IsScalar()) {
        const YAML::Mark mark = node.Mark();
        if (!is_quoted(node)) return std::nullopt;
        const std::size_t offset = offset_of(mark.line, mark.column);
        if (offset < source_.size() && !quote_closes(offset)) return position_of(offset);
        return std::nullopt;
    }
    if (node.IsSequence()) {
        for (const auto& element : node)
            if (auto found = unclosed_quote_in(element)) return found;
    } else if (node.IsMap()) {
        for (const auto& entry : node) {
            if (auto found = unclosed_quote_in(entry.first)) return found;
            if (auto found = unclosed_quote_in(entry.second)) return found;
        }
    }
    return std::nullopt;
}

// Without nodes (the parse failed): the first quote that opens a scalar
// (after `key: `, `- `, `[`, `{`, `,` or at the start of a line) and never
// closes, outside comments. A heuristic for the message only.
std::optional<SourceLocation> SpecReader::unclosed_quote() const {
    bool line_start = true;
    char previous = '\n';  // the last character that is not a space, on this line
    for (std::size_t i = 0; i < source_.size(); ++i) {
        const char c = source_[i];
        if (c == '\n') {
            line_start = true;
            previous = '\n';
            continue;
        }
        if (c == ' ' || c == '\t') continue;
        if (c == '#' && (line_start || source_[i - 1] == ' ' || source_[i - 1] == '\t')) {
            while (i + 1 < source_.size() && source_[i + 1] != '\n') ++i;
            continue;
        }
        const bool opens = line_start || std::string_view(":-[{,?").find(previous) != std::string_view::npos;
        if ((c == '"' || c == '\'') && opens) {
            if (!quote_closes(i)) return position_of(i);
            // Skip to the closing quote.
            const char quote = c;
            for (++i; i < source_.size(); ++i) {
                if (quote == '"' && source_[i] == '\\') {
                    ++i;
                    continue;
                }
                if (source_[i] == quote) {
                    if (quote == '\'' && i + 1 < source_.size() && source_[i + 1] == '\'') {
                        ++i;
                        continue;
                    }
                    break;
                }
            }
            previous = quote;
            line_start = false;
            continue;
        }
        line_start = false;
        previous = c;
    }
    return std::nullopt;
}

// The keys of a map, each checked against `allowed`.
Fields SpecReader::read_fields(const YAML::Node& map, const std::string& context, const std::vector<std::string>& allowed) {
    Fields fields;
    for (const auto& entry : map) {
        const YAML::Node& key = entry.first;
        if (!key.IsScalar()) {
            error(location(key), "expected a key name in " + context + ", got " + kind_of(key));
            continue;
        }
        const std::string& name = key.Scalar();
        if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
            error(location(key), "unknown key '" + name + "' in " + context + did_you_mean(name, allowed));
            if (const auto meant = closest_name(name, allowed)) fields.note_misspelling_of(*meant);
            continue;
        }
        if (fields.find(name) != nullptr) {
            error(location(key), "duplicate key '" + name + "' in " + context);
            continue;
        }
        fields.add(Field{name, key, entry.second});
    }
    return fields;
}

void SpecReader::require(const Fields& fields, const std::string& key, const std::string& context, const SourceLocation& where) {
    if (fields.given_or_misspelt(key)) return;
    error(where, context == "spec" ? "missing required key '" + key + "'"
                                   : "missing required key '" + key + "' in " + context);
}

namespace {

// The code points of valid UTF-8 text.
std::vector<char32_t> code_points(std::string_view s) {
    std::vector<char32_t> out;
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        const std::size_t extra = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : 3;
        char32_t code = extra == 0 ? c : extra == 1 ? (c & 0x1F) : extra == 2 ? (c & 0x0F) : (c & 0x07);
        for (std::size_t k = 1; k <= extra; ++k) code = (code << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
        out.push_back(code);
        i += extra + 1;
    }
    return out;
}

// Why a one-line text (a title, a label) cannot go into the comments of the
// files ambc writes, or nothing. These are refused, not escaped: a comment
// has no escape, so any rewriting would change the text the designer reads,
// and none of them has a use in a title (issue 24).
//  - A line break or another control character (C0, DEL, C1, U+2028/2029)
//    ends a comment in C++, Octave, gmsh and GetDP: what follows is code.
//  - A bidirectional formatting character makes a comment read differently
//    from what the compiler sees (CVE-2021-42574; GCC's -Wbidi-chars).
//  - A backslash at the end (spaces after it too, for GCC) continues a C or
//    C++ // comment onto the next line of code.
//  - ?? starts every trigraph, and ??/ is a backslash to a C compiler or a
//    C++ one before C++17 or with -trigraphs: at a line's end, a splice.
//  - /* and */ open and close block comments (C, C++, gmsh, GetDP).
// emit/codegen/text_escape.cpp refuses the same in every comment it writes (as an
// internal error: this check comes first); tests/unit/test_text_escape.cpp
// holds the two together.
std::optional<std::string> comment_text_problem(std::string_view text) {
    for (const char32_t c : code_points(text)) {
        if (c < 0x20 || c == 0x7F || (c >= 0x80 && c < 0xA0) || c == 0x2028 || c == 0x2029)
            return std::string("must be one line without control characters");
        if (c == 0x061C || c == 0x200E || c == 0x200F || (c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069))
            return fmt::format("contains the bidirectional formatting character U+{:04X}, which makes a comment of the "
                               "generated code read differently from what a compiler sees",
                               static_cast<unsigned>(c));
    }
    const auto last = text.find_last_not_of(' ');
    if (last != std::string_view::npos && text[last] == '\\')
        return std::string("ends in a backslash, which would continue a C or C++ comment of the generated header onto "
                           "its next line");
    if (text.find("??") != std::string_view::npos)
        return std::string("contains '?\?', which starts a trigraph in C and C++ ('?\?/' is a backslash to a compiler "
                           "with trigraphs): write '? ?'");
    for (const char* delimiter : {"/*", "*/"})
        if (text.find(delimiter) != std::string_view::npos)
            return fmt::format("contains '{}', which {} a block comment in C, C++, gmsh and GetDP", delimiter,
                               delimiter[0] == '/' ? "opens" : "closes");
    return std::nullopt;
}

}  // namespace

// Strings reach the comments of generated code (C++, Octave, gmsh, GetDP),
// HTML and JSON: JSON needs valid UTF-8, and a comment refuses what
// comment_text_problem names.
std::optional<std::string> SpecReader::read_string(const Field& field) {
    if (!field.value.IsScalar()) {
        error(location(field), "expected a string for '" + field.key + "', got " + kind_of(field.value));
        return std::nullopt;
    }
    const std::string& text = field.value.Scalar();
    if (!is_valid_utf8(text)) {
        error(location(field), "'" + field.key + "' is not valid UTF-8");
        return std::nullopt;
    }
    if (const auto problem = comment_text_problem(text)) {
        error(location(field), "'" + field.key + "' " + *problem);
        return std::nullopt;
    }
    return text;
}

// A list value; a missing value counts as an empty list.
std::optional<YAML::Node> SpecReader::read_list(const Field& field) {
    if (field.value.IsNull()) return YAML::Node(YAML::NodeType::Sequence);
    if (!field.value.IsSequence()) {
        error(location(field), "expected a list for '" + field.key + "', got " + kind_of(field.value));
        return std::nullopt;
    }
    return field.value;
}

// A map value; a missing value counts as an empty map.
std::optional<YAML::Node> SpecReader::read_map(const Field& field) {
    if (field.value.IsNull()) return YAML::Node(YAML::NodeType::Map);
    if (!field.value.IsMap()) {
        error(location(field), "expected a map for '" + field.key + "', got " + kind_of(field.value));
        return std::nullopt;
    }
    return field.value;
}

ExpressionText SpecReader::expression_text_of(const YAML::Node& scalar) const {
    ExpressionText expression{scalar.Scalar(), location(scalar), false};
    const YAML::Mark mark = scalar.Mark();
    if (mark.line >= 0 && mark.line < static_cast<int>(lines_.size())) {
        const std::string& line = lines_[mark.line];
        const auto first = static_cast<std::size_t>(expression.where.column - 1);
        expression.verbatim = first <= line.size() && line.compare(first, expression.text.size(), expression.text) == 0;
    }
    return expression;
}

std::optional<ExpressionText> SpecReader::read_expression_text(const Field& field) {
    if (!field.value.IsScalar()) {
        error(location(field),
              "expected a number or expression for '" + field.key + "', got " + kind_of(field.value));
        return std::nullopt;
    }
    return expression_text_of(field.value);
}

// `what` names the value in messages ("area of pole 3", "parameter 'A'").
// Every number the spec gives passes here once: a constant is settled
// (ir/constant_value.hpp: replaced by its converged value when 30 digits
// are not enough) and must fit a double, so that what is checked after is
// what the emitters write.
std::optional<ex> SpecReader::evaluate(const ExpressionText& expression, const NameScope& scope,
                                       const std::string& what) {
    ex value;
    try {
        value = parse_expression(expression.text, scope, expression.where);
    } catch (const AlreadyReported&) {
        return std::nullopt;
    } catch (const SpecError& e) {
        for (const auto& d : e.diagnostics()) error(expression.verbatim ? d.where : expression.where, d.message);
        return std::nullopt;
    }
    if (has_symbols(value)) {
        // Its constant parts (a gap's coefficients) are numbers the spec gives too.
        bool reliable = true;
        value = settle_parts(value, reliable);
        if (!reliable) {
            error(expression.where, unreliable_message("a constant in " + what));
            return std::nullopt;
        }
        return value;
    }
    const ir::ConstantValue v = ir::evaluate_constant(value);
    switch (v.status) {
        case ir::ConstantStatus::unreliable:
            error(expression.where, unreliable_message(what));
            return std::nullopt;
        case ir::ConstantStatus::too_large:
        case ir::ConstantStatus::too_small:
            error(expression.where, what + " is outside the range of double precision (" + v.text + ")");
            return std::nullopt;
        default:  // not a real number: each caller says so in its own words
            return v.replacement ? ex(*v.replacement) : value;
    }
}

// `e` with each maximal constant part (the constant terms of a sum, the
// constant factors of a product, taken together) replaced by its
// converged value where 30 digits are not enough; `reliable` is cleared
// when some part settles at no precision. Unchanged parts keep their form.
ex SpecReader::settle_parts(const ex& e, bool& reliable) {
    if (!has_symbols(e)) {
        if (GiNaC::is_exactly_a<GiNaC::numeric>(e)) return e;
        const ir::ConstantValue v = ir::evaluate_constant(e);
        if (v.status == ir::ConstantStatus::unreliable) reliable = false;
        return v.replacement ? ex(*v.replacement) : e;
    }
    const bool is_sum = GiNaC::is_exactly_a<GiNaC::add>(e), is_product = GiNaC::is_exactly_a<GiNaC::mul>(e);
    if (is_sum || is_product) {
        ex constant = is_sum ? 0 : 1;
        ex rest = is_sum ? 0 : 1;
        bool changed = false;
        for (std::size_t i = 0; i < e.nops(); ++i) {
            const ex& op = e.op(i);
            if (!has_symbols(op)) {
                constant = is_sum ? constant + op : constant * op;
                continue;
            }
            const ex settled = settle_parts(op, reliable);
            changed = changed || !settled.is_equal(op);
            rest = is_sum ? rest + settled : rest * settled;
        }
        const ex settled_constant = settle_parts(constant, reliable);
        changed = changed || !settled_constant.is_equal(constant);
        if (!changed) return e;
        return is_sum ? settled_constant + rest : settled_constant * rest;
    }
    struct Settle : GiNaC::map_function {
        bool& reliable;
        explicit Settle(bool& r) : reliable(r) {}
        ex operator()(const ex& part) override { return settle_parts(part, reliable); }
    } settle(reliable);
    return e.map(settle);  // the same object when no operand changed
}

std::optional<ex> SpecReader::read_constant(const Field& field, const std::string& what) {
    const auto text = read_expression_text(field);
    if (!text) return std::nullopt;
    return evaluate(*text, constant_scope_, what.empty() ? "'" + field.key + "'" : what);
}

// Every integer a spec gives (starts, seed, angles, magnitudes, an eddy
// order) is a constant expression like any other number: `360`, `4*90`,
// `n_poles/2` with n_poles a parameter. Whether it is written as a literal or
// not, a value that is not a whole number in [low, high] gets the one message
// below, at the value's position; an expression that does not evaluate gets
// the expression parser's positioned errors.
std::optional<long> SpecReader::read_integer(const Field& field, long low, long high) {
    const auto value = read_constant(field);
    if (!value) return std::nullopt;
    const auto fail = [&]() -> std::optional<long> {
        error(location(field), fmt::format("'{}' must be a whole number from {} to {}", field.key, low, high));
        return std::nullopt;
    };
    // Exactly when it is an exact number (a seed has 18 digits, more than a double holds) ...
    if (GiNaC::is_exactly_a<GiNaC::numeric>(*value)) {
        const auto& n = GiNaC::ex_to<GiNaC::numeric>(*value);
        if (n.is_integer()) {
            if (n < low || n > high) return fail();
            return n.to_long();
        }
        if (n.is_rational()) return fail();
    }
    // ... and otherwise (a value settled to a float, sqrt(4.0)) through the double every later stage sees.
    const auto number = real_value(*value);
    if (!number || *number != std::floor(*number) || *number < static_cast<double>(low) ||
        *number > static_cast<double>(high))
        return fail();
    return static_cast<long>(*number);
}

// "pole 2 has a non-positive area (-0.0001 m^2)": the value is printed
// because an expression that looks right can still come out negative.
void SpecReader::check_positive(const ex& value, const SourceLocation& where, const std::string& owner,
                                const std::string& quantity, const std::string& unit, const std::string& qualifier) {
    const ir::ConstantValue v = ir::evaluate_constant(value);
    switch (v.status) {
        case ir::ConstantStatus::real:
            if (v.value <= 0)
                error(where, owner + " has a non-positive " + quantity + qualifier + " (" + format_g(v.value) + " " + unit + ")");
            return;
        case ir::ConstantStatus::too_large:
        case ir::ConstantStatus::too_small:
            error(where, quantity + " of " + owner + qualifier + " is outside the range of double precision (" + v.text +
                             " " + unit + ")");
            return;
        case ir::ConstantStatus::unreliable:
            error(where, unreliable_message(quantity + " of " + owner + qualifier));
            return;
        default:
            error(where, quantity + " of " + owner + " is not a real number" + qualifier);
    }
}

// A list of distinct pole numbers longer than the pole count must repeat
// one: a single error instead of one per entry (a 24 MB 'failed' list
// took 46 s and 6 GB before).
bool SpecReader::fits_pole_count(const YAML::Node& list, const SourceLocation& where, const std::string& what,
                                 const std::string& entries) {
    const std::size_t limit = poles_complete_ ? actuator_.poles.size() : max_poles;
    if (list.size() <= limit) return true;
    error(where, fmt::format("{} lists {} {}, but the spec has {}", what, list.size(), entries,
                             poles_complete_ ? std::to_string(limit) + (limit == 1 ? " pole" : " poles")
                                             : "at most " + std::to_string(max_poles) + " poles"));
    return false;
}

// A 1-based pole number from a list of them. Returns it signed when
// `allow_sign`; nullopt (already reported) when it is not a valid one.
std::optional<int> SpecReader::read_pole_number(const YAML::Node& node, const std::string& list_key, const std::string& owner,
                                                bool allow_sign) {
    const std::string what = allow_sign ? "a signed pole number" : "a pole number";
    if (!node.IsScalar()) {
        error(location(node), "expected " + what + " for '" + list_key + "', got " + kind_of(node));
        return std::nullopt;
    }
    const std::string& text = node.Scalar();
    std::size_t digits_from = 0;
    if (allow_sign && !text.empty() && (text[0] == '-' || text[0] == '+')) digits_from = 1;
    const bool all_digits = text.size() > digits_from && text.size() - digits_from <= 9 &&
                            std::all_of(text.begin() + static_cast<long>(digits_from), text.end(),
                                        [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
    if (!all_digits) {
        error(location(node), "expected " + what + " for '" + list_key + "', got '" + text + "'");
        return std::nullopt;
    }
    const int number = std::stoi(text);
    const int magnitude = std::abs(number);
    if (magnitude == 0) {
        error(location(node), "pole numbers start at 1, got " + text);
        return std::nullopt;
    }
    const int pole_count = static_cast<int>(actuator_.poles.size());
    if (!poles_complete_) return std::nullopt;
    if (magnitude > pole_count) {
        error(location(node), owner + " names pole " + std::to_string(magnitude) + ", but the spec has " +
                                  std::to_string(pole_count) + (pole_count == 1 ? " pole" : " poles"));
        return std::nullopt;
    }
    return number;
}

// Every name in a spec ends up as a C++ name in the generated code, which
// must compile after any standard header, in strict and GNU modes.
bool SpecReader::check_identifier(const std::string& name, const SourceLocation& where) {
    if (name.size() > max_name_length) {
        error(where, fmt::format("a name of {} characters: at most {}", name.size(), max_name_length));
        return false;
    }
    if (!is_identifier(name)) {
        error(where, "'" + name + "' is not a valid name");
        return false;
    }
    if (is_cpp_keyword(name)) {
        error(where, "'" + name + "' is a C++ keyword and cannot be a name");
        return false;
    }
    if (name.find("__") != std::string::npos ||
        (name[0] == '_' && name.size() > 1 && std::isupper(static_cast<unsigned char>(name[1])))) {
        error(where, "'" + name + "' is reserved for the C++ implementation (" +
                         (name.find("__") != std::string::npos ? "it contains '__'" : "it starts with '_' and a capital letter") +
                         ") and cannot be a name");
        return false;
    }
    if (standard_macros().count(name) != 0) {
        error(where, "'" + name + "' is a macro of the C or C++ standard library and cannot be a name");
        return false;
    }
    if (name == "std" || name == "ambc") {
        error(where, "'" + name + "' is a namespace the generated code uses and cannot be a name");
        return false;
    }
    return true;
}

// A parameter or dof name: `what` is "parameter" or "dof".
bool SpecReader::check_name(const std::string& name, const SourceLocation& where, const std::string& what) {
    if (!check_identifier(name, where)) return false;
    if (is_reserved_name(name)) {
        error(where, what + " '" + name + "' would shadow the built-in '" + name + "'");
        return false;
    }
    return true;
}

std::optional<ex> SpecReader::read_positive(const Field& field, const std::string& owner, const std::string& unit) {
    auto value = read_constant(field);
    if (!value) return std::nullopt;
    const auto before = diagnostics_.size();
    check_positive(*value, location(field), owner, field.key, unit);
    if (diagnostics_.size() != before) return std::nullopt;
    return value;
}

std::optional<std::vector<ex>> SpecReader::read_constant_list(const Field& field, std::size_t expected_size,
                                                              const std::string& what) {
    const auto list = read_list(field);
    if (!list) return std::nullopt;
    if (list->size() != expected_size) {
        error(location(field), "'" + field.key + "' needs " + std::to_string(expected_size) + " entries (" + what +
                                   "), got " + std::to_string(list->size()));
        return std::nullopt;
    }
    std::vector<ex> values;
    bool ok = true;
    for (const auto& element : *list) {
        if (!element.IsScalar()) {
            error(location(element), "expected a number or expression in '" + field.key + "', got " + kind_of(element));
            ok = false;
            continue;
        }
        const auto value = evaluate(expression_text_of(element), constant_scope_, "entry of '" + field.key + "'");
        if (!value) {
            ok = false;
            continue;
        }
        if (!real_value(*value)) {
            error(location(element), "entry of '" + field.key + "' is not a real number");
            ok = false;
            continue;
        }
        values.push_back(*value);
    }
    if (!ok) return std::nullopt;
    return values;
}

}  // namespace ambc::spec::detail
