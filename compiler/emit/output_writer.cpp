#include "emit/output_writer.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace ambc::emit {

void write_files_atomically(const std::filesystem::path& output_dir, const std::vector<GeneratedFile>& files) {
    namespace fs = std::filesystem;
    std::vector<std::pair<fs::path, fs::path>> staged;  // temporary -> final
    auto discard = [&] {
        std::error_code ignored;
        for (const auto& [tmp, final_path] : staged) fs::remove(tmp, ignored);
    };
    try {
        for (const auto& file : files) {
            const fs::path target = output_dir / file.relative_path;
            fs::create_directories(target.parent_path());
            fs::path tmp = target;
            tmp += ".tmp." + std::to_string(::getpid());
            staged.emplace_back(tmp, target);
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            out << file.content;
            out.close();
            if (!out) throw std::runtime_error("cannot write " + tmp.string());
        }
        for (const auto& [tmp, target] : staged) fs::rename(tmp, target);
    } catch (const fs::filesystem_error& e) {
        discard();
        throw std::runtime_error(e.what());
    } catch (...) {
        discard();
        throw;
    }
}

}  // namespace ambc::emit
