// Which files `ambc compile` writes for a spec: a function of what the spec
// asks for alone, decided without deriving or solving anything, so that a
// build system knows every output before the compile runs (`ambc outputs`,
// which cmake/ambcGenerate.cmake reads at configure time).
#pragma once

#include <string>
#include <vector>

#include "ir/actuator.hpp"

namespace ambc::emit {

// Paths relative to the output directory ("<name>/<name>.hpp", ...), in the
// order `ambc compile` lists them.
[[nodiscard]] std::vector<std::string> output_files(const ir::Actuator& actuator);

// Every file name (without the folder) that a compile of some spec called
// `name` may write into <output dir>/<name>/: what a later compile may
// replace or remove there.
[[nodiscard]] std::vector<std::string> possible_output_names(const std::string& name);

}  // namespace ambc::emit
