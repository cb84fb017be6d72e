// Writes the C++ header a controller includes: constexpr model data at the
// nominal position and one straight-line function per quantity.
#pragma once

#include <string>

#include "model/magnetic_model.hpp"
#include "solve/nominal.hpp"

namespace ambc::emit {

struct GeneratedFile {
    std::string relative_path;  // e.g. "radial8/radial8.hpp", relative to the output directory
    std::string content;
};

GeneratedFile emit_header(const model::MagneticModel& model, const solve::NominalModel& nominal);

}  // namespace ambc::emit
