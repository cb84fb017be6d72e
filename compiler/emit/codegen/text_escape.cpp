#include "emit/codegen/text_escape.hpp"

#include <array>
#include <cstdio>

namespace ambc::emit::text {

namespace {

// Length of the UTF-8 sequence at s[at] and its code point, or 0 when the
// bytes there are not UTF-8 (overlong forms, surrogates and values above
// U+10FFFF included).
std::size_t decode(std::string_view s, std::size_t at, char32_t& code_point) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[at + k]); };
    const unsigned char b0 = byte(0);
    std::size_t length = 0;
    char32_t minimum = 0;
    if (b0 < 0x80) {
        code_point = b0;
        return 1;
    } else if ((b0 & 0xE0) == 0xC0) {
        length = 2, code_point = b0 & 0x1F, minimum = 0x80;
    } else if ((b0 & 0xF0) == 0xE0) {
        length = 3, code_point = b0 & 0x0F, minimum = 0x800;
    } else if ((b0 & 0xF8) == 0xF0) {
        length = 4, code_point = b0 & 0x07, minimum = 0x10000;
    } else {
        return 0;
    }
    if (at + length > s.size()) return 0;
    for (std::size_t k = 1; k < length; ++k) {
        if ((byte(k) & 0xC0) != 0x80) return 0;
        code_point = (code_point << 6) | (byte(k) & 0x3F);
    }
    if (code_point < minimum || code_point > 0x10FFFF || (code_point >= 0xD800 && code_point <= 0xDFFF)) return 0;
    return length;
}

std::string u_plus(char32_t code_point) {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "U+%04X", static_cast<unsigned>(code_point));
    return buffer;
}

// The reason no place of any language carries this code point, or nothing.
const char* unprintable(char32_t c) {
    if (c == '\n' || c == '\r' || c == 0x2028 || c == 0x2029 || c == 0x85 || c == '\v' || c == '\f')
        return "a line break";
    if (c < 0x20 || c == 0x7F || (c >= 0x80 && c < 0xA0)) return "a control character";
    if (c == 0x061C || c == 0x200E || c == 0x200F || (c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069))
        return "a bidirectional formatting character (a comment would read differently from what the compiler sees)";
    return nullptr;
}

void refuse_unprintable(std::string_view value) {
    for (std::size_t at = 0; at < value.size();) {
        char32_t c = 0;
        const std::size_t length = decode(value, at, c);
        if (length == 0) throw UnsafeText("bytes that are not UTF-8 at offset " + std::to_string(at));
        if (const char* why = unprintable(c)) throw UnsafeText(std::string(why) + " (" + u_plus(c) + ")");
        at += length;
    }
}

struct Hazard {
    std::string_view text;
    const char* meaning;
};

void refuse_any(std::string_view value, std::initializer_list<Hazard> hazards) {
    for (const auto& hazard : hazards)
        if (value.find(hazard.text) != std::string_view::npos)
            throw UnsafeText("'" + std::string(hazard.text) + "', " + hazard.meaning);
}

constexpr Hazard c_line_comment{"//", "which starts a comment"};
constexpr Hazard c_block_open{"/*", "which starts a block comment"};
constexpr Hazard c_block_close{"*/", "which ends a block comment"};
constexpr Hazard double_quote{"\"", "which starts or ends a string"};
constexpr Hazard single_quote{"'", "which starts or ends a string or character literal"};
constexpr Hazard backslash{"\\", "which escapes or splices what follows"};
// Every trigraph starts with ??, and ??/ is a backslash: at a line's end it
// continues a // comment onto the next line (C, and C++ before C++17 or
// with -trigraphs; GCC's -Wtrigraphs).
constexpr Hazard trigraph{"??", "which starts a trigraph in C and C++ (?\?/ is a backslash)"};

// A backslash at a line's end splices the next line onto a C++ // comment;
// GCC also splices when only spaces follow it.
void refuse_trailing_backslash(std::string_view value) {
    const auto last = value.find_last_not_of(' ');
    if (last != std::string_view::npos && value[last] == '\\')
        throw UnsafeText("a backslash at its end, which continues a C or C++ comment onto the next line");
}

std::string cxx_string(std::string_view value, bool character) {
    std::string out;
    for (std::size_t k = 0; k < value.size(); ++k) {
        const char c = value[k];
        if (c == '\\') out += "\\\\";
        else if (c == '"') out += "\\\"";
        else if (c == '\'' && character) out += "\\'";
        else if (c == '?' && k > 0 && value[k - 1] == '?') out += "\\?";  // ??/ as ?\?/: no trigraph
        else out += c;
    }
    return out;
}

std::string cxx(Place place, std::string_view value) {
    switch (place) {
        case Place::code:
            refuse_any(value, {double_quote, single_quote, backslash, c_line_comment, c_block_open, c_block_close, trigraph});
            return std::string(value);
        case Place::line_comment:
            refuse_trailing_backslash(value);
            refuse_any(value, {trigraph});
            return std::string(value);
        case Place::block_comment:
            refuse_any(value, {c_block_close, c_block_open, trigraph});
            return std::string(value);
        case Place::string: return cxx_string(value, false);
        case Place::character: return cxx_string(value, true);
        default: break;
    }
    throw std::logic_error(std::string("C++ has no place ") + place_name(place));
}

// gmsh 4.8 and GetDP 3.2 read // and /* */ comments and "..." strings; a
// backslash is an ordinary character in both (measured: a // comment ending
// in one does not continue, and gmsh has no \" in a string), so a " cannot
// be in a string at all. A % in a string is a Printf/Sprintf format.
std::string gmsh_like(Language language, Place place, std::string_view value) {
    switch (place) {
        case Place::code:
            refuse_any(value, {double_quote, backslash, c_line_comment, c_block_open, c_block_close});
            return std::string(value);
        case Place::line_comment: return std::string(value);
        case Place::block_comment:
            refuse_any(value, {c_block_close, c_block_open});
            return std::string(value);
        case Place::string:
            refuse_any(value, {double_quote, Hazard{"%", "which Printf and Sprintf read as a format"}});
            return std::string(value);
        default: break;
    }
    throw std::logic_error(std::string(language_name(language)) + " has no place " + place_name(place));
}

// Octave 7: % and # start a comment that a line break ends (neither a
// trailing backslash nor ... continues it: measured); ... continues code.
std::string octave(Place place, std::string_view value) {
    switch (place) {
        case Place::code:
            refuse_any(value, {Hazard{"%", "which starts a comment"}, Hazard{"#", "which starts a comment"}, double_quote,
                               single_quote, Hazard{"..", "which (as ...) continues the line"}});
            return std::string(value);
        case Place::line_comment: return std::string(value);
        case Place::string: {
            std::string out;
            for (const char c : value) out += c == '\\' ? "\\\\" : c == '"' ? "\\\"" : std::string(1, c);
            return out;
        }
        case Place::single_quoted: {
            std::string out;
            for (const char c : value) out += c == '\'' ? "''" : std::string(1, c);
            return out;
        }
        default: break;
    }
    throw std::logic_error(std::string("Octave has no place ") + place_name(place));
}

bool ends_with(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool identifier_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

}  // namespace

const char* language_name(Language language) {
    switch (language) {
        case Language::cxx: return "C++";
        case Language::octave: return "Octave";
        case Language::gmsh: return "gmsh";
        case Language::getdp: return "GetDP";
        case Language::html: return "HTML";
    }
    return "?";
}

const char* place_name(Place place) {
    switch (place) {
        case Place::code: return "code";
        case Place::line_comment: return "line comment";
        case Place::block_comment: return "block comment";
        case Place::string: return "string";
        case Place::character: return "character literal";
        case Place::single_quoted: return "single-quoted string";
        case Place::html: return "HTML text";
    }
    return "?";
}

Language language_of_template(std::string_view name) {
    if (ends_with(name, ".hpp.mustache") || ends_with(name, ".h.mustache") || ends_with(name, ".cpp.mustache"))
        return Language::cxx;
    if (ends_with(name, ".m.mustache")) return Language::octave;
    if (ends_with(name, ".geo.mustache")) return Language::gmsh;
    if (ends_with(name, ".pro.mustache")) return Language::getdp;
    if (ends_with(name, ".html.mustache")) return Language::html;
    throw std::logic_error("template " + std::string(name) +
                           ": no language for its kind of file (its escapes belong in emit/codegen/text_escape.cpp)");
}

std::string escape(Language language, Place place, std::string_view value) {
    refuse_unprintable(value);
    switch (language) {
        case Language::cxx: return cxx(place, value);
        case Language::gmsh:
        case Language::getdp: return gmsh_like(language, place, value);
        case Language::octave: return octave(place, value);
        case Language::html:
            if (place != Place::html) throw std::logic_error(std::string("HTML has no place ") + place_name(place));
            return html(value);
    }
    throw std::logic_error("unknown language");
}

void Lexer::feed(std::string_view literal) {
    for (std::size_t k = 0; k < literal.size(); ++k) {
        const char c = literal[k];
        const char next = k + 1 < literal.size() ? literal[k + 1] : '\0';
        const char after = k + 2 < literal.size() ? literal[k + 2] : '\0';
        if (skip_next_) {
            skip_next_ = false;
        } else if (language_ == Language::html) {
            // one place: the entity escape is right in text and in quoted attribute values
        } else if (language_ == Language::octave) {
            if (state_ == State::code && c == '.' && next == '.' && after == '.') state_ = State::line_comment;
            else feed_octave(c, next);
        } else {
            feed_c_family(c, next);
        }
        previous_ = c;
        if (c == '\n') previous_significant_ = '\n';
        else if (c != ' ') previous_significant_ = c;
    }
}

void Lexer::feed_c_family(char c, char next) {
    const bool cxx = language_ == Language::cxx;
    switch (state_) {
        case State::code:
            if (c == '/' && next == '/') state_ = State::line_comment, skip_next_ = true;
            else if (c == '/' && next == '*') state_ = State::block_comment, skip_next_ = true;
            else if (c == '"') {
                if (cxx && previous_ == 'R') throw std::logic_error("a raw string literal, which the template lexer does not follow");
                state_ = State::string;
            } else if (c == '\'' && cxx && !(previous_ >= '0' && previous_ <= '9')) {  // after a digit: a digit separator
                state_ = State::character;
            } else if (c == '\\' && next == '\n') {
                throw std::logic_error("a line spliced with a backslash, which the template lexer does not follow");
            }
            break;
        case State::line_comment:
            if (c == '\n') {
                if (cxx && previous_ == '\\') throw std::logic_error("a // comment continued with a backslash");
                state_ = State::code;
            }
            break;
        case State::block_comment:
            if (c == '*' && next == '/') state_ = State::code, skip_next_ = true;
            break;
        case State::string:
        case State::character:
            if (c == '\n') throw std::logic_error("a string or character literal open at the end of a line");
            if (c == '\\' && cxx) skip_next_ = true;
            else if (c == (state_ == State::string ? '"' : '\'')) state_ = State::code;
            break;
        case State::single_quoted: break;
    }
}

void Lexer::feed_octave(char c, char next) {
    switch (state_) {
        case State::code:
            if (c == '%' || c == '#') {
                if ((next == '{' || next == '}') && previous_significant_ == '\n')
                    throw std::logic_error("an Octave block comment, which the template lexer does not follow");
                state_ = State::line_comment;
            } else if (c == '"') {
                state_ = State::string;
            } else if (c == '\'') {
                // After a name, a closing bracket, a transpose or a dot, ' is the transpose.
                const char p = previous_;
                const bool transpose = identifier_char(p) || p == ')' || p == ']' || p == '}' || p == '\'' || p == '.';
                if (!transpose) state_ = State::single_quoted;
            }
            break;
        case State::line_comment:
            if (c == '\n') state_ = State::code;
            break;
        case State::string:
            if (c == '\n') throw std::logic_error("an Octave string open at the end of a line");
            if (c == '\\') skip_next_ = true;
            else if (c == '"' && next == '"') skip_next_ = true;
            else if (c == '"') state_ = State::code;
            break;
        case State::single_quoted:
            if (c == '\n') throw std::logic_error("an Octave string open at the end of a line");
            if (c == '\'' && next == '\'') skip_next_ = true;
            else if (c == '\'') state_ = State::code;
            break;
        default: break;
    }
}

Place Lexer::place() const {
    if (language_ == Language::html) return Place::html;
    switch (state_) {
        case State::code: return Place::code;
        case State::line_comment: return Place::line_comment;
        case State::block_comment: return Place::block_comment;
        case State::string: return Place::string;
        case State::character: return Place::character;
        case State::single_quoted: return Place::single_quoted;
    }
    return Place::code;
}

std::string shown_file_name(std::string_view file_name) {
    const auto slash = file_name.find_last_of('/');
    if (slash != std::string_view::npos) file_name = file_name.substr(slash + 1);
    std::string out;
    for (std::size_t at = 0; at < file_name.size();) {
        const char c = file_name[at];
        if (identifier_char(c) || c == '.' || c == '+' || c == '-') {
            out += c;
            ++at;
            continue;
        }
        char32_t code_point = 0;
        const std::size_t length = decode(file_name, at, code_point);
        out += '_';
        at += length == 0 ? 1 : length;
    }
    return out;
}

std::string json_string(std::string_view value) {
    std::string out;
    for (std::size_t at = 0; at < value.size();) {
        char32_t code_point = 0;
        const std::size_t length = decode(value, at, code_point);
        if (length == 0) {
            out += "\xEF\xBF\xBD";
            ++at;
        } else {
            out += value.substr(at, length);
            at += length;
        }
    }
    return out;
}

std::string html(std::string_view value) {
    std::string out;
    for (const char c : value) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '\'': out += "&#39;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string gnuplot_string(std::string_view value) {
    refuse_unprintable(value);
    std::string out = "'";
    for (const char c : value) out += c == '\'' ? "''" : std::string(1, c);
    return out + "'";
}


}  // namespace ambc::emit::text
