// Writes generated files so that a failure never leaves half of them behind.
#pragma once

#include <filesystem>
#include <vector>

#include "emit/header_emitter.hpp"

namespace ambc::emit {

// Writes every file to a temporary name beside its target first, then renames
// them all. If any write fails, the temporaries are removed and the earlier
// output stays as it was. Throws std::runtime_error with the path on failure.
void write_files_atomically(const std::filesystem::path& output_dir, const std::vector<GeneratedFile>& files);

}  // namespace ambc::emit
