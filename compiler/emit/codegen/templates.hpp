// The emitter's text templates (templates/*.mustache), embedded at build time.
#pragma once

#include <map>
#include <string>

namespace ambc::emit {

// File name (e.g. "header.hpp.mustache") -> template text.
const std::map<std::string, std::string>& embedded_templates();

}  // namespace ambc::emit
