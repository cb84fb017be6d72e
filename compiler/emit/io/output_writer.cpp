#include "emit/io/output_writer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "emit/io/output_plan.hpp"
#include "interruption.hpp"

namespace ambc::emit {

namespace {

namespace fs = std::filesystem;

std::runtime_error system_error(const std::string& what, const fs::path& path, int error) {
    return std::runtime_error(what + " " + path.string() + ": " + std::strerror(error));
}

void write_all(int fd, const std::string& content, const fs::path& shown) {
    const char* data = content.data();
    std::size_t left = content.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            const int error = errno;
            ::close(fd);
            throw system_error("cannot write", shown, error);
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
}

// Creates `path` (which must not exist) with `content`; `shown` is the path
// the message names (the final one, not the temporary).
void create_file(const fs::path& path, const std::string& content, const fs::path& shown) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) throw system_error("cannot create", shown, errno);
    write_all(fd, content, shown);
    if (::close(fd) != 0) throw system_error("cannot write", shown, errno);
}

bool is_regular(const fs::path& path) {
    std::error_code ec;
    return fs::is_regular_file(fs::symlink_status(path, ec));
}

std::optional<std::string> read_regular_file(const fs::path& path) {
    if (!is_regular(path)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return std::nullopt;
    return text;
}

// What an entry of the output folder is, for a message that refuses it.
std::string kind_of_entry(const fs::path& path) {
    std::error_code ec;
    const auto status = fs::symlink_status(path, ec);
    if (fs::is_symlink(status)) return "a symbolic link";
    if (fs::is_directory(status)) return "a directory";
    if (fs::is_regular_file(status)) return "a file";
    return "a special file";
}

// Carries an unchanged file into the staging folder with its time stamp: a
// hard link where the file system has them, else a copy dated as the original.
bool carry_over(const fs::path& old_file, const fs::path& staged) {
    if (::link(old_file.c_str(), staged.c_str()) == 0) return true;
    std::error_code ec;
    const auto when = fs::last_write_time(old_file, ec);
    if (ec) return false;
    if (!fs::copy_file(old_file, staged, ec) || ec) {
        fs::remove(staged, ec);
        return false;
    }
    fs::last_write_time(staged, when, ec);
    return !ec;
}

// PID_MAX_LIMIT of 64-bit Linux: no process id is larger.
constexpr long largest_pid = 4194304;

// The process id in a staging folder's name, "<name>.tmp.<pid>" or
// "<name>.tmp.<pid>.<k>" (pid and k without leading zeros), or nullopt.
std::optional<long> staging_owner(const std::string& entry, const std::string& name) {
    const std::string prefix = name + ".tmp.";
    if (entry.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    const auto digits_from = [&](std::size_t from) {
        std::size_t end = from;
        while (end < entry.size() && std::isdigit(static_cast<unsigned char>(entry[end]))) ++end;
        return end;
    };
    const std::size_t start = prefix.size(), end = digits_from(start);
    if (end == start || end - start > 7 || entry[start] == '0') return std::nullopt;
    const long pid = std::strtol(entry.c_str() + start, nullptr, 10);
    if (pid > largest_pid) return std::nullopt;
    if (end == entry.size()) return pid;
    if (entry[end] != '.') return std::nullopt;
    const std::size_t k_end = digits_from(end + 1);
    if (k_end == end + 1 || k_end != entry.size() || entry[end + 1] == '0' || k_end - end > 4) return std::nullopt;
    return pid;
}

std::string marker_text(const std::string& staging_name) {
    return "ambc staging folder " + staging_name +
           ": the next compile removes it once the process that made it has ended\n";
}

bool is_marker_of(const fs::path& marker, const std::string& staging_name) {
    const auto text = read_regular_file(marker);
    return text && *text == marker_text(staging_name);
}

// A staging folder is stale when the process that made it no longer runs (or
// is this one: a process of the same id that ran before it left it).
bool stale(long pid) {
    if (pid == static_cast<long>(::getpid())) return true;
    return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// Removes the regular files called `names` in `folder`, then `folder` if
// that emptied it; anything else stays. True when the folder is gone.
bool remove_owned_folder(const fs::path& folder, const std::vector<std::string>& names) {
    std::error_code ec;
    const auto status = fs::symlink_status(folder, ec);
    if (!fs::exists(status)) return true;
    if (!fs::is_directory(status)) return false;
    for (const auto& name : names)
        if (is_regular(folder / name)) ::unlink((folder / name).c_str());
    return ::rmdir(folder.c_str()) == 0 || errno == ENOENT;
}

fs::path with_suffix(fs::path path, const char* suffix) {
    path += suffix;
    return path;
}

struct Staged {
    std::string name;
    std::vector<std::string> known;  // what a compile of `name` may write (output_plan.hpp)
    fs::path folder, staging, marker;
    std::vector<std::string> previous;  // ambc's files in the folder before
    bool published = false;
    ReplacedSet result;
};

// Removes what one set's staging left: the staging folder (or, once
// published, the old folder that took its path), the aside folder of the
// two-rename exchange, and the marker once both are gone. Under hold().
void discard(Staged& s) {
    if (s.marker.empty()) return;
    const bool gone = remove_owned_folder(s.staging, s.known) & remove_owned_folder(with_suffix(s.staging, ".old"), s.known);
    if (gone) {
        ::unlink(s.marker.c_str());
        s.marker.clear();
    } else {
        s.result.kept.push_back(s.staging);
    }
}

// Removes the staging folders killed runs left beside <name>/: those with
// ambc's marker whose process has ended.
void remove_stale_staging(const fs::path& output_dir, const std::string& name, const std::vector<std::string>& known,
                          std::vector<fs::path>& kept) {
    std::vector<std::string> staging_names;
    std::error_code ec;
    for (fs::directory_iterator it(output_dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string entry = it->path().filename().string();
        const std::string_view suffix = ".ambc";
        if (entry.size() <= suffix.size() || entry.compare(entry.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
        const std::string base = entry.substr(0, entry.size() - suffix.size());
        if (staging_owner(base, name)) staging_names.push_back(base);
    }
    for (const auto& base : staging_names) {
        const fs::path marker = output_dir / (base + ".ambc");
        if (!stale(*staging_owner(base, name)) || !is_marker_of(marker, base)) continue;
        const fs::path staging = output_dir / base;
        const bool gone = remove_owned_folder(staging, known) & remove_owned_folder(with_suffix(staging, ".old"), known);
        if (gone) ::unlink(marker.c_str());
        else kept.push_back(staging);
    }
}

// Puts the staging folder in the place of the spec's folder. Under hold().
void publish(Staged& s) {
    if (::rename(s.staging.c_str(), s.folder.c_str()) == 0) {  // no folder yet
        s.published = true;
        return;
    }
    if (errno != EEXIST && errno != ENOTEMPTY) throw system_error("cannot create", s.folder, errno);
    if (::renameat2(AT_FDCWD, s.staging.c_str(), AT_FDCWD, s.folder.c_str(), RENAME_EXCHANGE) == 0) {
        s.published = true;
        return;
    }
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) throw system_error("cannot replace", s.folder, errno);
    // No atomic exchange here: move the old folder aside, then the new one in.
    const fs::path aside = with_suffix(s.staging, ".old");
    if (::rename(s.folder.c_str(), aside.c_str()) != 0) throw system_error("cannot replace", s.folder, errno);
    if (::rename(s.staging.c_str(), s.folder.c_str()) != 0) {
        const int error = errno;
        ::rename(aside.c_str(), s.folder.c_str());
        throw system_error("cannot replace", s.folder, error);
    }
    s.published = true;
    ::rename(aside.c_str(), s.staging.c_str());  // removed with the staging folder's path
}

// Which of <name>/'s entries are earlier outputs; throws for the folder, or
// anything in it, that ambc did not write.
std::vector<std::string> earlier_outputs(const fs::path& folder, const std::vector<std::string>& known) {
    std::vector<std::string> previous;
    std::error_code ec;
    const auto status = fs::symlink_status(folder, ec);
    if (!fs::exists(status)) return previous;
    if (fs::is_symlink(status))
        throw std::runtime_error("cannot write " + folder.string() +
                                 ": it is a symbolic link; ambc replaces the folder as a whole, so it writes no folder "
                                 "through a link: remove the link or choose another output directory");
    if (!fs::is_directory(status))
        throw std::runtime_error("cannot write " + folder.string() + ": it exists and is not a directory");
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string file_name = it->path().filename().string();
        const bool named_as_output = std::find(known.begin(), known.end(), file_name) != known.end();
        if (named_as_output && is_regular(it->path())) {
            previous.push_back(file_name);
            continue;
        }
        throw std::runtime_error("cannot write " + folder.string() + ": it holds " + file_name +
                                 (named_as_output ? ", " + kind_of_entry(it->path()) + " of an output's name" : std::string()) +
                                 ", which ambc did not write; ambc replaces the folder as a whole, so move that away or "
                                 "choose another output directory");
    }
    if (ec) throw system_error("cannot read", folder, ec.value());
    std::sort(previous.begin(), previous.end());
    return previous;
}

// Creates the set's marker, then its staging folder, under a name no entry
// has yet. Under hold().
void make_staging(const fs::path& output_dir, Staged& s) {
    const std::string base = s.name + ".tmp." + std::to_string(::getpid());
    for (int k = 0; k < 1000; ++k) {
        const std::string staging_name = k == 0 ? base : base + "." + std::to_string(k);
        const fs::path marker = output_dir / (staging_name + ".ambc"), staging = output_dir / staging_name;
        std::error_code ec;
        if (fs::exists(fs::symlink_status(staging, ec)) || fs::exists(fs::symlink_status(with_suffix(staging, ".old"), ec)))
            continue;
        try {
            create_file(marker, marker_text(staging_name), marker);
        } catch (const std::runtime_error&) {
            if (errno == EEXIST) continue;
            throw;
        }
        s.marker = marker;
        if (::mkdir(staging.c_str(), 0777) != 0) {
            const int error = errno;
            ::unlink(marker.c_str());
            s.marker.clear();
            if (error == EEXIST) continue;
            throw system_error("cannot create", staging, error);
        }
        s.staging = staging;
        return;
    }
    throw std::runtime_error("cannot create a staging folder for " + s.folder.string() + ": every name " + base +
                             ".<k> is taken");
}

void stage(const fs::path& output_dir, const std::vector<const GeneratedFile*>& files, Staged& s) {
    s.known = possible_output_names(s.name);
    s.folder = output_dir / s.name;
    s.result.folder = s.folder;
    {
        auto lock = interruption::hold();
        remove_stale_staging(output_dir, s.name, s.known, s.result.kept);
    }
    s.previous = earlier_outputs(s.folder, s.known);
    {
        auto lock = interruption::hold();
        make_staging(output_dir, s);
    }
    for (const GeneratedFile* file : files) {
        const std::string file_name = fs::path(file->relative_path).filename().string();
        const fs::path old_file = s.folder / file_name, staged = s.staging / file_name;
        const bool same = std::find(s.previous.begin(), s.previous.end(), file_name) != s.previous.end() &&
                          read_regular_file(old_file) == file->content;
        {
            auto lock = interruption::hold();
            if (same && carry_over(old_file, staged)) s.result.unchanged.push_back(file_name);
            else {
                create_file(staged, file->content, old_file);
                s.result.written.push_back(file_name);
            }
        }
        interruption::test_point("staging");
    }
    for (const auto& old : s.previous)
        if (std::none_of(files.begin(), files.end(), [&](const GeneratedFile* f) {
                return fs::path(f->relative_path).filename() == old;
            }))
            s.result.removed.push_back(old);
}

}  // namespace

void check_output_directory(const fs::path& output_dir) {
    std::error_code ec;
    const auto status = fs::status(output_dir, ec);
    if (fs::exists(status) && !fs::is_directory(status))
        throw std::runtime_error("cannot write into " + output_dir.string() + ": it exists and is not a directory");
}

std::vector<ReplacedSet> replace_output_sets(const fs::path& output_dir, const std::vector<GeneratedFile>& files) {
    // Files by folder, in the order given.
    std::vector<std::pair<std::string, std::vector<const GeneratedFile*>>> sets;
    for (const auto& file : files) {
        const fs::path relative(file.relative_path);
        const std::string name = relative.begin()->string();
        if (relative.is_absolute() || std::distance(relative.begin(), relative.end()) != 2)
            throw std::logic_error("generated file outside its spec's folder: " + file.relative_path);
        auto it = std::find_if(sets.begin(), sets.end(), [&](const auto& s) { return s.first == name; });
        if (it == sets.end()) sets.push_back({name, {&file}});
        else it->second.push_back(&file);
    }

    check_output_directory(output_dir);
    std::error_code ec;
    fs::create_directories(output_dir, ec);
    if (ec) throw system_error("cannot create", output_dir, ec.value());
    // Never reallocated (reserved), and changed only under hold(): the
    // signal's cleanup reads it from another thread.
    std::vector<Staged> staged;
    staged.reserve(sets.size());
    const interruption::Cleanup on_signal([&staged] {
        for (auto& s : staged) discard(s);
    });
    try {
        for (const auto& [name, members] : sets) {
            {
                auto lock = interruption::hold();
                staged.emplace_back();
                staged.back().name = name;
            }
            stage(output_dir, members, staged.back());
        }
        interruption::test_point("staged");
        for (std::size_t i = 0; i < staged.size(); ++i) {
            {
                auto lock = interruption::hold();
                publish(staged[i]);
            }
            if (i == 0) interruption::test_point("published");
            // The staging path now holds the old folder.
            auto lock = interruption::hold();
            discard(staged[i]);
        }
    } catch (...) {
        auto lock = interruption::hold();
        for (auto& s : staged) discard(s);
        throw;
    }
    std::vector<ReplacedSet> results;
    auto lock = interruption::hold();
    for (auto& s : staged) results.push_back(std::move(s.result));
    staged.clear();
    return results;
}

// ---- files written one by one, with a fingerprint ---------------------------

namespace {

constexpr std::string_view comment_tag = "ambc fingerprint: ";
constexpr std::string_view json_tag = "\"ambc_fingerprint\": \"";
constexpr std::size_t fingerprint_digits = 16;

// FNV-1a, 64 bits: a check against accidents (a user's own file of the same
// name, an edit), not against someone forging a file on purpose.
std::uint64_t fnv1a(std::string_view text) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

// Where the fingerprint's digits begin: after the last tag of either kind.
std::optional<std::size_t> fingerprint_position(const std::string& text) {
    std::optional<std::size_t> at;
    for (const std::string_view tag : {comment_tag, json_tag}) {
        const std::size_t p = text.rfind(tag);
        if (p != std::string::npos && (!at || p + tag.size() > *at)) at = p + tag.size();
    }
    if (!at || *at + fingerprint_digits > text.size()) return std::nullopt;
    return at;
}

// `text` with its fingerprint's digits as zeros: what the fingerprint is of.
std::string zeroed(std::string text, std::size_t at) {
    text.replace(at, fingerprint_digits, std::string(fingerprint_digits, '0'));
    return text;
}

bool fingerprint_matches(const std::string& text) {
    const auto at = fingerprint_position(text);
    if (!at) return false;
    const std::string digits = text.substr(*at, fingerprint_digits);
    return digits == fmt::format("{:016x}", fnv1a(zeroed(text, *at)));
}

std::string with_fingerprint(const std::string& content, Fingerprint style) {
    const std::string zeros(fingerprint_digits, '0');
    std::string text = content;
    switch (style) {
        case Fingerprint::line_comment:
        case Fingerprint::markup_comment:
            if (!text.empty() && text.back() != '\n') text += '\n';
            text += style == Fingerprint::line_comment ? "// " + std::string(comment_tag) + zeros + "\n"
                                                       : "<!-- " + std::string(comment_tag) + zeros + " -->\n";
            break;
        case Fingerprint::json_member: {
            // A top-level object as nlohmann::json's dump(2) writes it: the
            // member goes in before its closing brace.
            const std::size_t close = text.find_last_of('}');
            if (text.empty() || text.front() != '{' || close == std::string::npos)
                throw std::logic_error("write_owned_file: JSON content that is not an object");
            text.erase(close);
            while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
            text += (text == "{" ? "\n  " : ",\n  ") + std::string(json_tag) + zeros + "\"\n}\n";
            break;
        }
    }
    const std::size_t at = *fingerprint_position(text);
    text.replace(at, fingerprint_digits, fmt::format("{:016x}", fnv1a(text)));
    return text;
}

// Writes `text` to a new file in `dir` and gives it the name `path` (which
// may exist: replaced). Where the file system offers O_TMPFILE the file has
// no name until it is whole, so a kill while writing leaves nothing; it then
// gets the name <file>.tmp.<pid>[.<k>] for the moment before the rename, as
// the file written elsewhere does all along. That name is removed on an
// error or a signal.
void write_and_rename(const fs::path& dir, const fs::path& path, const std::string& text) {
    const std::string base = path.filename().string() + ".tmp." + std::to_string(::getpid());
    fs::path temporary;
    std::optional<interruption::Cleanup> on_signal;
    // Names the temporary by `make` (false with errno EEXIST: taken, try the next name).
    const auto claim = [&](const std::function<bool(const fs::path&)>& make) {
        for (int k = 0; k < 1000; ++k) {
            const fs::path candidate = dir / (k == 0 ? base : base + "." + std::to_string(k));
            auto lock = interruption::hold();
            if (make(candidate)) {
                temporary = candidate;
                on_signal.emplace([candidate] { ::unlink(candidate.c_str()); });
                return true;
            }
            if (errno != EEXIST) return false;
        }
        errno = EEXIST;
        return false;
    };
    try {
        bool written = false;
        if (const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666); fd >= 0) {
            write_all(fd, text, path);
            const std::string proc = "/proc/self/fd/" + std::to_string(fd);
            written = claim([&](const fs::path& candidate) {
                return ::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, candidate.c_str(), AT_SYMLINK_FOLLOW) == 0;
            });
            ::close(fd);  // not linked (no /proc): written again below, under a name
        }
        if (!written) {
            int fd = -1;
            if (!claim([&](const fs::path& candidate) {
                    fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
                    return fd >= 0;
                }))
                throw system_error("cannot create a temporary file for", path, errno);
            write_all(fd, text, path);
            if (::close(fd) != 0) throw system_error("cannot write", path, errno);
        }
        auto lock = interruption::hold();
        if (::rename(temporary.c_str(), path.c_str()) != 0) throw system_error("cannot write", path, errno);
        temporary.clear();
    } catch (...) {
        if (!temporary.empty()) ::unlink(temporary.c_str());
        throw;
    }
}

}  // namespace

void check_replaceable(const fs::path& path) {
    std::error_code ec;
    const auto status = fs::symlink_status(path, ec);
    if (!fs::exists(status)) return;
    if (!fs::is_regular_file(status))
        throw std::runtime_error("cannot write " + path.string() + ": it is " + kind_of_entry(path) +
                                 " that ambc did not write; move it or choose another directory");
    const auto text = read_regular_file(path);
    if (!text) throw system_error("cannot read", path, errno ? errno : EIO);
    if (!fingerprint_matches(*text))
        throw std::runtime_error("cannot write " + path.string() +
                                 ": a file ambc did not write is there (it carries no ambc fingerprint of its content: "
                                 "another program's, or edited since ambc wrote it); ambc replaces only its own, so "
                                 "move that file or choose another directory");
}

void write_owned_file(const fs::path& path, const std::string& content, Fingerprint style) {
    check_replaceable(path);
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw system_error("cannot create", dir, ec.value());
    write_and_rename(dir, path, with_fingerprint(content, style));
}

}  // namespace ambc::emit
