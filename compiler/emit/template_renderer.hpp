// Renders an embedded mustache template, refusing to emit text with a hole
// or a value nobody reads.
//
// kainjow mustache HTML-escapes by default and renders a missing variable as
// empty text without a word; generated C++ must have neither, so this wrapper
// turns escaping off and checks every tag against the context first. A key
// the emitter sets but no tag of the template names is refused too: it is a
// value the emitter computed for nothing, or a tag renamed on one side only.
#pragma once

#include <kainjow/mustache.hpp>

#include <string>
#include <vector>

namespace ambc::emit {

// The top-level context of one template: a mustache object that remembers
// which keys were set, so that the renderer can refuse the unused ones.
class TemplateContext {
public:
    void set(const std::string& key, const kainjow::mustache::data& value) {
        keys_.push_back(key);
        data_.set(key, value);
    }
    [[nodiscard]] const kainjow::mustache::data& data() const { return data_; }
    [[nodiscard]] const std::vector<std::string>& keys() const { return keys_; }

private:
    kainjow::mustache::data data_;
    std::vector<std::string> keys_;
};

// Throws std::logic_error naming the template and the tag when a variable or
// section the template uses is absent from the context, or a key of the
// context is named by no tag (a bug in the emitter, never a user error).
// Tags are read with mustache's delimiter changes ({{=<% %>=}}).
std::string render_template(const std::string& template_name, const TemplateContext& context);
// The same for a template given as text (tests).
std::string render_template_text(const std::string& template_name, const std::string& text,
                                 const TemplateContext& context);

}  // namespace ambc::emit
