// `ambc report SPEC --html DIR`: one self-contained page a designer reads.
//
// It is drawn from the JSON report alone (the contract other tools rely on),
// so every section that the JSON has, the page shows, and nothing else.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace ambc::emit {

// The whole page (SVG figures inline). Throws std::runtime_error when gnuplot fails.
std::string html_report(const nlohmann::ordered_json& report);

}  // namespace ambc::emit
