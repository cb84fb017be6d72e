#include "emit/codegen/template_renderer.hpp"

#include <set>
#include <stdexcept>
#include <vector>

#include "emit/codegen/templates.hpp"
#include "emit/codegen/text_escape.hpp"

namespace ambc::emit {

namespace {

using kainjow::mustache::data;

void require_tag(const std::string& template_name, const std::vector<const data*>& scopes, const std::string& tag) {
    for (const data* scope : scopes)
        if (scope->is_object() && scope->get(tag) != nullptr) return;
    throw std::logic_error("template " + template_name + " uses '" + tag + "', which the emitter did not set");
}

struct Tag {
    char kind = 0;  // '#', '^', '/', '=' (set delimiters) or 0 for a variable
    std::string name;
    bool escaped = false;     // {{name}}, as against {{{name}}} and {{&name}}
    std::size_t begin = 0;    // the tag's text in the template: [begin, end)
    std::size_t end = 0;
    std::string open, close;  // the delimiters in force at the tag
};

// Every variable and section tag of a template, in order, read as mustache
// reads them: `{{name}}`, `{{{name}}}`, `{{&name}}`, sections, and set-delimiter
// tags `{{=<% %>=}}` changing what the following tags look like. Comments
// and partials are not used by ambc's templates and are refused.
std::vector<Tag> tags_of(const std::string& template_name, const std::string& text) {
    std::vector<Tag> tags;
    std::string open = "{{", close = "}}";
    const auto fail = [&](const std::string& what) {
        throw std::logic_error("template " + template_name + ": " + what);
    };
    const auto trim = [](std::string s) {
        const auto first = s.find_first_not_of(" \t");
        const auto last = s.find_last_not_of(" \t");
        return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
    };
    std::size_t at = 0;
    while ((at = text.find(open, at)) != std::string::npos) {
        Tag tag;
        tag.begin = at;
        tag.open = open;
        tag.close = close;
        std::size_t inner = at + open.size();
        std::string end = close;
        bool triple = false;
        if (open == "{{" && inner < text.size() && text[inner] == '{') {  // {{{name}}}: unescaped
            ++inner;
            end = "}}}";
            triple = true;
        }
        const std::size_t stop = text.find(end, inner);
        if (stop == std::string::npos) fail("unclosed tag at offset " + std::to_string(at));
        std::string content = trim(text.substr(inner, stop - inner));
        at = stop + end.size();
        tag.end = at;
        if (content.empty()) fail("empty tag");
        const char first = content.front();
        if (first == '=') {  // set delimiters: =<open> <close>=
            if (content.size() < 2 || content.back() != '=') fail("bad set-delimiter tag '" + content + "'");
            const std::string pair = trim(content.substr(1, content.size() - 2));
            const auto space = pair.find_first_of(" \t");
            if (space == std::string::npos) fail("bad set-delimiter tag '" + content + "'");
            open = pair.substr(0, space);
            close = trim(pair.substr(space));
            tag.kind = '=';
            tags.push_back(tag);
            continue;
        }
        if (first == '!' || first == '>') fail("comment or partial tag '" + content + "' (not used by ambc)");
        tag.escaped = !triple && first != '&';
        if (first == '#' || first == '^' || first == '/' || first == '&') {
            tag.kind = first == '&' ? 0 : first;
            content = trim(content.substr(1));
        }
        if (tag.kind != 0) tag.escaped = false;
        tag.name = content;
        tags.push_back(tag);
    }
    return tags;
}

// Walks the tags in order; inside a section every element of the list must
// provide the section's variables (or an enclosing scope must).
void check_tags(const std::string& template_name, const std::vector<Tag>& tags, const data& context) {
    struct Section {
        std::string name;
        std::vector<const data*> scopes;  // candidate scopes for tags inside it
        bool renders = true;              // false inside an empty list: nothing there is looked up
    };
    std::vector<Section> stack{{"", {&context}, true}};
    for (const Tag& tag : tags) {
        if (tag.kind == '=') continue;
        const std::string& name = tag.name;
        if (tag.kind == '/') {
            if (stack.size() < 2 || stack.back().name != name)
                throw std::logic_error("template " + template_name + ": unbalanced section '" + name + "'");
            stack.pop_back();
            continue;
        }
        if (!stack.back().renders) {
            if (tag.kind != 0) stack.push_back({name, {}, false});
            continue;
        }
        require_tag(template_name, stack.back().scopes, name);
        if (tag.kind == 0) continue;
        // Entering a section: the first list element stands for the rest (the
        // emitter builds every element with the same keys).
        std::vector<const data*> scopes;
        bool renders = true;
        for (const data* scope : stack.back().scopes) {
            const data* value = scope->is_object() ? scope->get(name) : nullptr;
            if (value == nullptr) continue;
            if (value->is_non_empty_list()) scopes.push_back(&value->list_value().front());
            else if (value->is_list() || value->is_false()) renders = (tag.kind == '^');
            else scopes.push_back(value);
            break;
        }
        scopes.insert(scopes.end(), stack.back().scopes.begin(), stack.back().scopes.end());
        stack.push_back({name, scopes, renders});
    }
    if (stack.size() != 1) throw std::logic_error("template " + template_name + ": unclosed section");
}

void refuse_unused_keys(const std::string& template_name, const std::vector<Tag>& tags,
                        const std::vector<std::string>& keys) {
    std::set<std::string> named;
    for (const Tag& tag : tags)
        if (tag.kind != '=') named.insert(tag.name);
    for (const auto& key : keys)
        if (named.count(key) == 0)
            throw std::logic_error("the emitter sets '" + key + "', which template " + template_name + " never uses");
}

// An escaped value tag with its place in the template's language.
struct PlacedTag {
    std::string name;
    text::Place place;
    std::size_t line;  // 1-based, in the template
};

// Marks around each escaped value in the rendered text, so that it can be
// escaped for its place afterwards (mustache's own escape sees the value
// only): start, the tag's index, separator, the value, end. Control
// characters: no escaped value survives with one (text::escape refuses
// them), and a raw one with them is refused.
constexpr char mark_start = '\x02', mark_separator = '\x1f', mark_end = '\x03';

// Whether two characters side by side, one from a value and one from the
// text next to it (or from the next value), make what neither has alone:
// // or /* or */ across the seam, or ?? (a trigraph's start); Octave: ..
// (of ..., which continues a line of code).
bool joins(text::Language language, text::Place place, char left, char right) {
    switch (language) {
        case text::Language::cxx:
        case text::Language::gmsh:
        case text::Language::getdp:
            return (left == '/' && (right == '/' || right == '*')) || (left == '*' && right == '/') ||
                   (left == '?' && right == '?' && language == text::Language::cxx);
        case text::Language::octave: return place == text::Place::code && left == '.' && right == '.';
        case text::Language::html: return false;
    }
    return true;
}

// Follows the template's text in its language, gives every escaped value
// tag its place (comment, string or code), and returns the template with
// each such tag made raw between marks. Sections must end in the place they
// start in (but see below), so that a section rendered many times or none
// leaves the places of what follows as they are.
std::string place_tags(const std::string& template_name, const std::string& text, const std::vector<Tag>& tags,
                       text::Language language, std::vector<PlacedTag>& placed) {
    text::Lexer lexer(language);
    std::string marked;
    std::size_t line = 1, at = 0;
    std::vector<std::pair<std::string, text::Place>> sections;
    const auto fail = [&](const std::string& what) {
        throw std::logic_error("template " + template_name + ", line " + std::to_string(line) + ": " + what);
    };
    const auto feed = [&](std::size_t from, std::size_t to) {
        if (to <= from) return;
        const std::string_view literal(text.data() + from, to - from);
        try {
            lexer.feed(literal);
        } catch (const std::logic_error& e) {
            fail(e.what());
        }
        for (const char c : literal) line += c == '\n';
        marked.append(literal);
    };
    for (const Tag& tag : tags) {
        feed(at, tag.begin);
        at = tag.end;
        const std::string tag_text = text.substr(tag.begin, tag.end - tag.begin);
        if (tag.kind == '#' || tag.kind == '^') {
            sections.emplace_back(tag.name, lexer.place());
        } else if (tag.kind == '/') {
            // One exception: a section of code that ends in a // comment
            // right before a line break (`{{#x}}int a;  // why{{/x}}`): the
            // break ends the comment whether or not the section renders, and
            // a repeat of it in that comment holds nothing a comment cannot
            // (code's escapes refuse more than a comment's).
            const bool comment_to_line_end = !sections.empty() && sections.back().second == text::Place::code &&
                                             lexer.place() == text::Place::line_comment &&
                                             (tag.end == text.size() || text[tag.end] == '\n');
            if (!sections.empty() && sections.back().second != lexer.place() && !comment_to_line_end)
                fail("section '" + tag.name + "' starts in a " + text::place_name(sections.back().second) + " and ends in a " +
                     text::place_name(lexer.place()));
            if (!sections.empty()) sections.pop_back();
        }
        if (tag.kind != 0) {
            marked += tag_text;
            continue;
        }
        const text::Place place = lexer.place();
        if (!tag.escaped) {
            marked += tag_text;
            continue;
        }
        marked += mark_start + std::to_string(placed.size()) + mark_separator + tag.open + "&" + tag.name + tag.close + mark_end;
        placed.push_back({tag.name, place, line});
    }
    feed(at, text.size());
    if (lexer.place() != text::Place::code && lexer.place() != text::Place::line_comment && lexer.place() != text::Place::html)
        fail(std::string("the template ends in a ") + text::place_name(lexer.place()));
    return marked;
}

// Escapes each marked value for its place; refuses a raw value with control
// characters (a line break excepted) and a mark that a raw value forged.
std::string escape_marked(const std::string& template_name, const std::string& rendered, text::Language language,
                          const std::vector<PlacedTag>& placed) {
    std::string out;
    out.reserve(rendered.size());
    const auto fail = [&](const std::string& what) { throw std::logic_error("template " + template_name + ": " + what); };
    for (std::size_t at = 0; at < rendered.size();) {
        const char c = rendered[at];
        if (c == mark_start) {
            const std::size_t separator = rendered.find(mark_separator, at);
            const std::size_t end = rendered.find(mark_end, at);
            if (separator == std::string::npos || end == std::string::npos || separator > end) fail("a broken value mark");
            const std::string value = rendered.substr(separator + 1, end - separator - 1);
            const std::string digits = rendered.substr(at + 1, separator - at - 1);
            if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
                value.find(mark_start) != std::string::npos || std::stoul(digits) >= placed.size())
                fail("a forged value mark");
            const std::size_t index = std::stoul(digits);
            const PlacedTag& tag = placed[index];
            std::string escaped;
            try {
                escaped = text::escape(language, tag.place, value);
            } catch (const text::UnsafeText& e) {
                fail("line " + std::to_string(tag.line) + ": the value of '" + tag.name + "' cannot be in a " +
                     text::language_name(language) + " " + text::place_name(tag.place) + ": it contains " + e.what());
            }
            // The seams: the character before the value (the text's, or the
            // previous value's) with its first, its last with the one after
            // (a next value's first is checked with that value).
            const char before = out.empty() ? '\n' : out.back();
            const char after = end + 1 < rendered.size() ? rendered[end + 1] : '\n';
            const bool seam = escaped.empty() ? joins(language, tag.place, before, after)
                                              : joins(language, tag.place, before, escaped.front()) ||
                                                    (after != mark_start && joins(language, tag.place, escaped.back(), after));
            if (seam)
                fail("line " + std::to_string(tag.line) + ": the value of '" + tag.name +
                     "' and the text beside it make a comment delimiter, trigraph or continuation");
            out += escaped;
            at = end + 1;
            continue;
        }
        const auto byte = static_cast<unsigned char>(c);
        const bool allowed = c == '\n' || (c == '\t' && language == text::Language::html);  // gnuplot's SVG indents with tabs
        if ((byte < 0x20 || byte == 0x7f) && !allowed)
            fail("a raw value carries the control character " + std::to_string(byte) + " into the output");
        out += c;
        ++at;
    }
    return out;
}

}  // namespace

std::string render_template_text(const std::string& template_name, const std::string& text,
                                 const TemplateContext& context) {
    const text::Language language = text::language_of_template(template_name);
    const std::vector<Tag> tags = tags_of(template_name, text);
    check_tags(template_name, tags, context.data());
    refuse_unused_keys(template_name, tags, context.keys());
    std::vector<PlacedTag> placed;
    const std::string marked = place_tags(template_name, text, tags, language, placed);
    kainjow::mustache::mustache renderer(marked);
    if (!renderer.is_valid())
        throw std::logic_error("template " + template_name + ": " + renderer.error_message());
    // Every escaped tag was made raw between marks above: mustache's own
    // (HTML) escape has nothing left to do, and doing it would be a bug.
    renderer.set_custom_escape([template_name](const std::string&) -> std::string {
        throw std::logic_error("template " + template_name + ": a value reached mustache's own escape");
    });
    return escape_marked(template_name, renderer.render(context.data()), language, placed);
}

std::string render_template(const std::string& template_name, const TemplateContext& context) {
    const auto& templates = embedded_templates();
    const auto found = templates.find(template_name);
    if (found == templates.end()) throw std::logic_error("no embedded template " + template_name);
    return render_template_text(template_name, found->second, context);
}

}  // namespace ambc::emit
