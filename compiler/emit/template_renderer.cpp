#include "emit/template_renderer.hpp"

#include <regex>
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

// Walks the tags in order; inside a section every element of the list must
// provide the section's variables (or an enclosing scope must).
void check_tags(const std::string& template_name, const std::string& text, const data& context) {
    static const std::regex tag_pattern(R"(\{\{\s*([#^/]?)\s*([A-Za-z_][A-Za-z0-9_.]*)\s*\}\})");
    struct Section {
        std::string name;
        std::vector<const data*> scopes;  // candidate scopes for tags inside it
        bool renders = true;              // false inside an empty list: nothing there is looked up
    };
    std::vector<Section> stack{{"", {&context}, true}};
    for (auto it = std::sregex_iterator(text.begin(), text.end(), tag_pattern); it != std::sregex_iterator(); ++it) {
        const std::string kind = (*it)[1];
        const std::string name = (*it)[2];
        if (kind == "/") {
            if (stack.size() < 2 || stack.back().name != name)
                throw std::logic_error("template " + template_name + ": unbalanced section '" + name + "'");
            stack.pop_back();
            continue;
        }
        if (!stack.back().renders) {
            if (!kind.empty()) stack.push_back({name, {}, false});
            continue;
        }
        require_tag(template_name, stack.back().scopes, name);
        if (kind.empty()) continue;
        // Entering a section: the first list element stands for the rest (the
        // emitter builds every element with the same keys).
        std::vector<const data*> scopes;
        bool renders = true;
        for (const data* scope : stack.back().scopes) {
            const data* value = scope->is_object() ? scope->get(name) : nullptr;
            if (value == nullptr) continue;
            if (value->is_non_empty_list()) scopes.push_back(&value->list_value().front());
            else if (value->is_list() || value->is_false()) renders = (kind == "^");
            else scopes.push_back(value);
            break;
        }
        scopes.insert(scopes.end(), stack.back().scopes.begin(), stack.back().scopes.end());
        stack.push_back({name, scopes, renders});
    }
    if (stack.size() != 1) throw std::logic_error("template " + template_name + ": unclosed section");
}

}  // namespace

std::string render_template(const std::string& template_name, const kainjow::mustache::data& context) {
    const auto& templates = embedded_templates();
    const auto found = templates.find(template_name);
    if (found == templates.end()) throw std::logic_error("no embedded template " + template_name);
    check_tags(template_name, found->second, context);
    kainjow::mustache::mustache renderer(found->second);
    if (!renderer.is_valid())
        throw std::logic_error("template " + template_name + ": " + renderer.error_message());
    renderer.set_custom_escape([](const std::string& s) { return s; });
    return renderer.render(context);
}

}  // namespace ambc::emit
