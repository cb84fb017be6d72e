// `ambc report SPEC`: the derived model for a person at a terminal.
#pragma once

#include <string>

#include "model/magnetic_model.hpp"
#include "solve/nominal.hpp"

namespace ambc::emit {

std::string text_report(const model::MagneticModel& model, const solve::NominalModel& nominal);

}  // namespace ambc::emit
