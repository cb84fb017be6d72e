// Renders an embedded mustache template, refusing to emit text with a hole,
// a value nobody reads, or a value that would change what the text means.
//
// kainjow mustache HTML-escapes every {{value}} and renders a missing
// variable as empty text without a word. Here a template's language comes
// from its name (header.hpp.mustache: C++; see text::language_of_template),
// the template's text is followed in that language to find each {{value}}'s
// place (code, comment or string), and the value goes through that place's
// escape (emit/codegen/text_escape.hpp): a string gets its \" and \\, a comment
// refuses a line break, */ and a trailing backslash, HTML gets entities. So
// a new {{value}} is safe wherever it is put. {{{value}}} (or {{&value}})
// inserts generated code or several lines as they are: only for text the
// emitter made from numbers, names and escaped pieces.
//
// Every tag is checked against the context first; a key the emitter sets but
// no tag of the template names is refused too: it is a value the emitter
// computed for nothing, or a tag renamed on one side only.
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
// section the template uses is absent from the context, a key of the
// context is named by no tag, or a value has no safe form in its place (a
// bug in the emitter or a gap in the front end's checks, never a user error).
// Tags are read with mustache's delimiter changes ({{=<% %>=}}).
std::string render_template(const std::string& template_name, const TemplateContext& context);
// The same for a template given as text (tests).
std::string render_template_text(const std::string& template_name, const std::string& text,
                                 const TemplateContext& context);

}  // namespace ambc::emit
