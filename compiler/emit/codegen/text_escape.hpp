// Text from a spec (its file name, title, labels, expressions) on its way
// into the files ambc writes for other tools: C++, Octave, gmsh, GetDP, HTML,
// JSON and gnuplot (which ambc starts without a shell: child_process.hpp). Each of those languages
// has its own rules for where a comment or a string ends and what a
// backslash does; they are all here, one language beside the next, so that
// nothing from a spec reaches a tool's input except through them (issue 24:
// a file name with a line break once put a gmsh SystemCall, live C++ and an
// Octave system() into the generated files).
//
// The template renderer (template_renderer.cpp) follows each template's text
// with the Lexer of its language, so it knows for every {{value}} whether it
// sits in code, in a comment or in a string, and passes the value through
// escape() for that place. A value is escaped where the place has an escape
// (a string literal's \" and \\), and refused with UnsafeText where it has
// none (a line break in a comment, */ in a block comment): a refusal here is
// an internal error, because the front end refuses such text first, with
// its position in the spec (frontend/reader_core.cpp, read_string).
//
// Self-contained (no other ambc header) so that it can move with emit/.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace ambc::emit::text {

// The languages of ambc's templates.
enum class Language { cxx, octave, gmsh, getdp, html };

// Where a value sits in its language's text.
enum class Place {
    code,           // outside comments and strings
    line_comment,   // // (C++, gmsh, GetDP), % or # (Octave)
    block_comment,  // /* */
    string,         // "..." (C++, gmsh, GetDP, Octave's double-quoted)
    character,      // '...' (C++)
    single_quoted,  // '...' (Octave)
    html,           // HTML text or a quoted attribute value
};

const char* language_name(Language language);
const char* place_name(Place place);

// The language a template writes, from its file name ("header.hpp.mustache":
// C++). A template of another kind is refused (std::logic_error): its
// language needs its escapes here first.
Language language_of_template(std::string_view template_name);

// A value that has no safe form in its place.
class UnsafeText : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

// The value as text that means the same in `place` of `language` and leaves
// it where it started (the same line, comment or string), or UnsafeText.
// Every place refuses what no place of any language carries on one line:
// invalid UTF-8, control characters (C0, DEL, C1), the Unicode line and
// paragraph separators, and the bidirectional formatting characters that
// make a comment read differently from what the compiler sees
// (CVE-2021-42574, GCC's -Wbidi-chars).
std::string escape(Language language, Place place, std::string_view value);

// Follows a template's literal text in its language, to tell the place of
// the value tags between the pieces. Values are assumed not to move the
// place (escape() sees to it). Throws std::logic_error on what it does not
// follow (a raw string, a line spliced with a backslash, an Octave block
// comment) or on a string still open at a line's end.
class Lexer {
public:
    explicit Lexer(Language language) : language_(language) {}
    void feed(std::string_view literal);
    [[nodiscard]] Place place() const;
    [[nodiscard]] Language language() const { return language_; }

private:
    enum class State { code, line_comment, block_comment, string, character, single_quoted };
    void feed_c_family(char c, char next);
    void feed_octave(char c, char next);
    Language language_;
    State state_ = State::code;
    char previous_ = '\n';          // the last character fed, '\n' at the start of a line
    char previous_significant_ = '\n';  // the last one that is not a space (Octave: transpose or string)
    bool skip_next_ = false;        // after a backslash in a string, or the second character of // /* */
};

// A file name as generated text shows it: the name's last component, with
// every character outside A-Z a-z 0-9 . _ + - replaced by '_' (one per
// character of a UTF-8 name), so that it is safe in every comment of every
// language above. Plain names (specs/*.yaml) come out as they are; the full
// name is in the JSON report only.
std::string shown_file_name(std::string_view file_name);

// The text with every byte sequence that is not UTF-8 replaced by U+FFFD:
// JSON (nlohmann's dump) takes UTF-8 only, and a file name need not be.
std::string json_string(std::string_view value);

// HTML text and attribute values: < > & ' " as entities.
std::string html(std::string_view value);

// A gnuplot string constant in single quotes, the one kind gnuplot neither
// runs `backquoted` commands in nor reads backslash escapes in (gnuplot
// 5.4: "set title \"`cmd`\"" runs cmd). A line break, which would end the
// command, is refused (UnsafeText).
std::string gnuplot_string(std::string_view value);

}  // namespace ambc::emit::text

namespace ambc::emit {
// Text made safe for HTML content and attribute values (< > & ' ").
inline std::string escape_html(const std::string& s) { return text::html(s); }
}  // namespace ambc::emit
