#include "emit/template_renderer.hpp"

#include <set>
#include <stdexcept>
#include <vector>

#include "emit/templates.hpp"

namespace ambc::emit {

namespace {

using kainjow::mustache::data;

void require_tag(const std::string& template_name, const std::vector<const data*>& scopes, const std::string& tag) {
    for (const data* scope : scopes)
        if (scope->is_object() && scope->get(tag) != nullptr) return;
    throw std::logic_error("template " + template_name + " uses '" + tag + "', which the emitter did not set");
}

struct Tag {
    char kind = 0;  // '#', '^', '/' or 0 for a variable
    std::string name;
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
        std::size_t inner = at + open.size();
        std::string end = close;
        if (open == "{{" && inner < text.size() && text[inner] == '{') {  // {{{name}}}: unescaped
            ++inner;
            end = "}}}";
        }
        const std::size_t stop = text.find(end, inner);
        if (stop == std::string::npos) fail("unclosed tag at offset " + std::to_string(at));
        std::string content = trim(text.substr(inner, stop - inner));
        at = stop + end.size();
        if (content.empty()) fail("empty tag");
        const char first = content.front();
        if (first == '=') {  // set delimiters: =<open> <close>=
            if (content.size() < 2 || content.back() != '=') fail("bad set-delimiter tag '" + content + "'");
            const std::string pair = trim(content.substr(1, content.size() - 2));
            const auto space = pair.find_first_of(" \t");
            if (space == std::string::npos) fail("bad set-delimiter tag '" + content + "'");
            open = pair.substr(0, space);
            close = trim(pair.substr(space));
            continue;
        }
        if (first == '!' || first == '>') fail("comment or partial tag '" + content + "' (not used by ambc)");
        Tag tag;
        if (first == '#' || first == '^' || first == '/' || first == '&') {
            tag.kind = first == '&' ? 0 : first;
            content = trim(content.substr(1));
        }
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
    for (const Tag& tag : tags) named.insert(tag.name);
    for (const auto& key : keys)
        if (named.count(key) == 0)
            throw std::logic_error("the emitter sets '" + key + "', which template " + template_name + " never uses");
}

}  // namespace

std::string render_template_text(const std::string& template_name, const std::string& text,
                                 const TemplateContext& context) {
    const std::vector<Tag> tags = tags_of(template_name, text);
    check_tags(template_name, tags, context.data());
    refuse_unused_keys(template_name, tags, context.keys());
    kainjow::mustache::mustache renderer(text);
    if (!renderer.is_valid())
        throw std::logic_error("template " + template_name + ": " + renderer.error_message());
    renderer.set_custom_escape([](const std::string& s) { return s; });
    return renderer.render(context.data());
}

std::string render_template(const std::string& template_name, const TemplateContext& context) {
    const auto& templates = embedded_templates();
    const auto found = templates.find(template_name);
    if (found == templates.end()) throw std::logic_error("no embedded template " + template_name);
    return render_template_text(template_name, found->second, context);
}

}  // namespace ambc::emit
