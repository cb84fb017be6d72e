// Writes generated files so that a reader never sees a mixed or half-written
// set, and so that ambc never removes or replaces a file it cannot prove it
// wrote.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "emit/targets/header_emitter.hpp"

namespace ambc::emit {

// What replacing one spec's folder did.
struct ReplacedSet {
    std::filesystem::path folder;        // <output_dir>/<name>, as given (not normalised)
    std::vector<std::string> unchanged;  // file names whose content was already there: time stamp kept
    std::vector<std::string> written;    // file names with new content
    std::vector<std::string> removed;    // earlier outputs the spec no longer produces
    // Leftovers of ambc's own (a killed run's staging folder, the old folder
    // after the exchange) that hold something ambc did not write, and so stay
    // where they are: paths, for a warning.
    std::vector<std::filesystem::path> kept;
};

// Replaces each spec's folder <output_dir>/<name>/ by exactly the files given
// for it (relative paths "<name>/<file>"), as one set: every file is written
// into a staging folder <output_dir>/<name>.tmp.<pid>/ first (".<k>" added
// when a folder of that name is there already), and that folder then takes
// the place of <name>/ in one atomic exchange (renameat2 RENAME_EXCHANGE;
// where the file system lacks it, two renames with a moment in which <name>/
// is absent, never mixed). A file whose content is unchanged is carried over
// as a hard link, so its time stamp stays and a build does not redo what
// includes it. Earlier outputs the spec no longer produces disappear with the
// old folder (ReplacedSet::removed names them).
//
// What ambc removes, it can prove it wrote:
//  * in <name>/, only regular files with the names a compile of `name` writes
//    (output_plan.hpp); anything else there (a directory or link of such a
//    name, any other file) makes the compile refuse the folder, unchanged;
//  * a staging folder only with its marker <staging>.ambc beside it, a file
//    ambc creates (O_EXCL) before the folder and whose text names it; and
//    inside it, again only regular files of those names, then the folder if
//    that left it empty. A killed run's staging folder is removed by the next
//    compile once the process that made it has ended.
// SIGINT, SIGTERM and SIGHUP while writing remove this run's staging folders
// (interruption.hpp). Every folder is staged before any is replaced; on an
// error nothing of this run is left and earlier output stays.
// Throws std::runtime_error naming the path and the reason.
std::vector<ReplacedSet> replace_output_sets(const std::filesystem::path& output_dir,
                                             const std::vector<GeneratedFile>& files);

// Throws std::runtime_error when `output_dir` exists and is not a directory:
// checked before solving, so that a wrong -o fails at once.
void check_output_directory(const std::filesystem::path& output_dir);

// Files ambc writes one by one (the FE check's, the HTML report) carry the
// proof that ambc wrote them: a fingerprint of their content, in a comment of
// the file's language, so that a later run may replace them, and only them.
enum class Fingerprint {
    line_comment,    // a last line "// ambc fingerprint: <hex>" (gmsh, GetDP)
    markup_comment,  // a last line "<!-- ambc fingerprint: <hex> -->" (HTML, SVG)
    json_member,     // a last member "ambc_fingerprint": "<hex>" of the top-level object
};

// Throws std::runtime_error unless `path` is absent or a regular file whose
// fingerprint matches its content (written by ambc and not edited since).
void check_replaceable(const std::filesystem::path& path);

// Writes `content` with its fingerprint to `path` through a temporary file
// (unnamed where the file system allows, so a killed run leaves nothing) and
// a rename; refuses, as check_replaceable, a file there that ambc did not
// write. Throws std::runtime_error naming the path and the reason.
void write_owned_file(const std::filesystem::path& path, const std::string& content, Fingerprint style);

}  // namespace ambc::emit
