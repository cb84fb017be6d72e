// Renders an embedded mustache template, refusing to emit text with a hole.
//
// kainjow mustache HTML-escapes by default and renders a missing variable as
// empty text without a word; generated C++ must have neither, so this wrapper
// turns escaping off and checks every tag against the context first.
#pragma once

#include <kainjow/mustache.hpp>

#include <string>

namespace ambc::emit {

// Throws std::logic_error naming the template and the tag when a variable or
// section the template uses is absent from the context (a bug in the emitter,
// never a user error).
std::string render_template(const std::string& template_name, const kainjow::mustache::data& context);

}  // namespace ambc::emit
