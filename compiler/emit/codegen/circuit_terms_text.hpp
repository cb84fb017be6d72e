// What the model adds to the papers' ideal magnetic circuit (issue 16), in
// words, for the generated header's comment and the reports.
#pragma once

#include <string>
#include <vector>

#include "ir/actuator.hpp"

namespace ambc::emit {

// One line each; for the ideal circuit the one line the headers have always
// carried, so their text does not change.
std::vector<std::string> circuit_terms_lines(const ir::Actuator& actuator);

}  // namespace ambc::emit
