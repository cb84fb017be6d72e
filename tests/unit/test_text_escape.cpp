// Text from a spec on its way into other tools' languages (issue 24): the
// escapes of emit/codegen/text_escape.hpp for each language and place, the
// renderer's choice of place from a template's text, the front end refusing
// what no comment can carry (and nothing a comment can), and the tools
// themselves reading the escaped text back: gnuplot and the shell here, the
// C++ compiler, Octave, gmsh and GetDP in tests/hostile_names_check.cmake.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "emit/codegen/template_renderer.hpp"
#include "emit/codegen/text_escape.hpp"
#include "fem/cross_section.hpp"
#include "frontend/spec_reader.hpp"
#include "ir/diagnostics.hpp"
#include "pipeline.hpp"

namespace {

namespace fs = std::filesystem;
using ambc::emit::render_template_text;
using ambc::emit::TemplateContext;
namespace text = ambc::emit::text;
using text::Language;
using text::Place;

const std::vector<std::string> line_breaks_and_controls = {"a\nb", "a\rb", "a\tb", std::string("a\0b", 3), "a\x7f",
                                                           "a\xC2\x85" "b" /* NEL */, "a\xE2\x80\xA8" "b" /* U+2028 */,
                                                           "a\xE2\x80\xAE" "b" /* U+202E, right-to-left override */,
                                                           "a\xE2\x81\xA6" "b" /* U+2066 */, "\xff" /* not UTF-8 */};

TEST(TextEscape, EveryPlaceRefusesLineBreaksControlsAndBidiCharacters) {
    const std::vector<std::pair<Language, Place>> places = {
        {Language::cxx, Place::code},           {Language::cxx, Place::line_comment},  {Language::cxx, Place::block_comment},
        {Language::cxx, Place::string},         {Language::cxx, Place::character},     {Language::octave, Place::code},
        {Language::octave, Place::line_comment}, {Language::octave, Place::string},    {Language::octave, Place::single_quoted},
        {Language::gmsh, Place::line_comment},  {Language::gmsh, Place::string},       {Language::getdp, Place::line_comment},
        {Language::html, Place::html}};
    for (const auto& [language, place] : places)
        for (const auto& value : line_breaks_and_controls)
            EXPECT_THROW(text::escape(language, place, value), text::UnsafeText)
                << text::language_name(language) << " " << text::place_name(place) << ": " << value;
}

TEST(TextEscape, CxxStringsAndCharactersAreEscapedCommentsRefuseWhatEndsOrSplicesThem) {
    EXPECT_EQ(text::escape(Language::cxx, Place::string, R"(say "hi" \ ??/ it's)"), R"(say \"hi\" \\ ?\?/ it's)");
    EXPECT_EQ(text::escape(Language::cxx, Place::character, "'"), R"(\')");
    // A // comment carries quotes, a backslash inside, */ and /*.
    const std::string plain = R"(quotes " ' \ inside, */ and /* and // too)";
    EXPECT_EQ(text::escape(Language::cxx, Place::line_comment, plain), plain);
    EXPECT_THROW(text::escape(Language::cxx, Place::line_comment, "ends in \\"), text::UnsafeText);
    EXPECT_THROW(text::escape(Language::cxx, Place::line_comment, "ends in \\  "), text::UnsafeText);
    EXPECT_THROW(text::escape(Language::cxx, Place::line_comment, "trigraph ?\?/ inside"), text::UnsafeText);
    EXPECT_THROW(text::escape(Language::cxx, Place::block_comment, "closes */ it"), text::UnsafeText);
    EXPECT_THROW(text::escape(Language::cxx, Place::block_comment, "nests /* one"), text::UnsafeText);
    for (const char* code : {"\"s\"", "'c'", "a // b", "a /* b", "x \\", "a ?? b"})
        EXPECT_THROW(text::escape(Language::cxx, Place::code, code), text::UnsafeText) << code;
    EXPECT_EQ(text::escape(Language::cxx, Place::code, "{{0.5, -1}, {2e-3, 4}}"), "{{0.5, -1}, {2e-3, 4}}");
}

TEST(TextEscape, OctaveGmshGetdpAndHtml) {
    EXPECT_EQ(text::escape(Language::octave, Place::single_quoted, R"(it's "q" \n)"), R"(it''s "q" \n)");
    EXPECT_EQ(text::escape(Language::octave, Place::string, R"(it's "q" \n)"), R"(it's \"q\" \\n)");
    // Octave ends a comment at the line break whatever precedes it (measured: \ and ... do not continue it).
    EXPECT_EQ(text::escape(Language::octave, Place::line_comment, R"(50% 'q' "q" ... \)"), R"(50% 'q' "q" ... \)");
    for (const char* code : {"a % b", "a # b", "'s'", "\"s\"", "a ..."})
        EXPECT_THROW(text::escape(Language::octave, Place::code, code), text::UnsafeText) << code;
    // gmsh has no escape in a string: a " cannot be in one, and % is Printf's.
    EXPECT_THROW(text::escape(Language::gmsh, Place::string, "a \" b"), text::UnsafeText);
    EXPECT_THROW(text::escape(Language::getdp, Place::string, "50%"), text::UnsafeText);
    EXPECT_EQ(text::escape(Language::gmsh, Place::line_comment, "a \\"), "a \\");  // measured: does not continue
    EXPECT_EQ(text::escape(Language::html, Place::html, R"(<b class='x'>"&"</b>)"),
              "&lt;b class=&#39;x&#39;&gt;&quot;&amp;&quot;&lt;/b&gt;");
}

// Where the template lexer puts a value, language by language.
Place place_after(Language language, const std::string& literal) {
    text::Lexer lexer(language);
    lexer.feed(literal);
    return lexer.place();
}

TEST(TextEscape, LexerFollowsCommentsStringsAndCode) {
    EXPECT_EQ(place_after(Language::cxx, "int a = "), Place::code);
    EXPECT_EQ(place_after(Language::cxx, "int a = 1;  // "), Place::line_comment);
    EXPECT_EQ(place_after(Language::cxx, "// \"x\n"), Place::code);
    EXPECT_EQ(place_after(Language::cxx, "/* a \" b "), Place::block_comment);
    EXPECT_EQ(place_after(Language::cxx, "/* a */ const char* s = \"a \\\" "), Place::string);
    EXPECT_EQ(place_after(Language::cxx, "#include \""), Place::string);
    EXPECT_EQ(place_after(Language::cxx, "char c = '"), Place::character);
    EXPECT_EQ(place_after(Language::cxx, "int n = 1'000; // "), Place::line_comment);  // a digit separator
    EXPECT_THROW(place_after(Language::cxx, "auto s = R\"(x"), std::logic_error);
    EXPECT_THROW(place_after(Language::cxx, "const char* s = \"open\n"), std::logic_error);
    EXPECT_EQ(place_after(Language::octave, "x = 'a''b"), Place::single_quoted);
    EXPECT_EQ(place_after(Language::octave, "x = y' + "), Place::code);  // a transpose
    EXPECT_EQ(place_after(Language::octave, "x = \"a\"\"b"), Place::string);
    EXPECT_EQ(place_after(Language::octave, "x = 1; % 'a "), Place::line_comment);
    EXPECT_EQ(place_after(Language::octave, "x = [1, ... "), Place::line_comment);
    EXPECT_THROW(place_after(Language::octave, "%{\n"), std::logic_error);
    EXPECT_EQ(place_after(Language::gmsh, "Printf(\"a \\"), Place::string);  // no escapes in gmsh: still open
    EXPECT_EQ(place_after(Language::gmsh, "x = 'a"), Place::code);
}

TEST(TextEscape, TheRendererEscapesEachValueForItsPlace) {
    TemplateContext context;
    context.set("t", std::string(R"(say "hi" \ there)"));
    context.set("n", std::string("42"));
    const std::string cxx = "// {{t}}\nconst char* s = \"{{t}}\";\nint x = {{n}};  // {{n}}\n";
    EXPECT_EQ(render_template_text("t.hpp.mustache", cxx, context),
              "// say \"hi\" \\ there\nconst char* s = \"say \\\"hi\\\" \\\\ there\";\nint x = 42;  // 42\n");
    TemplateContext m;
    m.set("t", std::string(R"(it's "q")"));
    EXPECT_EQ(render_template_text("t.m.mustache", "% {{t}}\nx = '{{t}}';\ny = \"{{t}}\";\n", m),
              "% it's \"q\"\nx = 'it''s \"q\"';\ny = \"it's \\\"q\\\"\";\n");
    TemplateContext h;
    h.set("t", std::string("<b>&</b>"));
    EXPECT_EQ(render_template_text("t.html.mustache", "<h1 title='{{t}}'>{{t}}</h1>", h),
              "<h1 title='&lt;b&gt;&amp;&lt;/b&gt;'>&lt;b&gt;&amp;&lt;/b&gt;</h1>");
}

std::string render_failure(const std::string& name, const std::string& text, const TemplateContext& context) {
    try {
        render_template_text(name, text, context);
    } catch (const std::logic_error& e) {
        return e.what();
    }
    return "";
}

TEST(TextEscape, TheRendererRefusesAValueItsPlaceCannotCarry) {
    TemplateContext context;
    context.set("t", std::string("q\nnamespace evil {}"));
    const std::string message = render_failure("x.hpp.mustache", "// from {{t}}.\n", context);
    EXPECT_NE(message.find("x.hpp.mustache: line 1: the value of 't' cannot be in a C++ line comment: it contains a line break"),
              std::string::npos)
        << message;
    // Raw values ({{{t}}}) are the emitter's own code and go in as they are.
    EXPECT_EQ(render_template_text("x.hpp.mustache", "{{{t}}}\n", context), "q\nnamespace evil {}\n");
    TemplateContext g;
    g.set("t", std::string("a\nSystemCall \"id\";"));
    EXPECT_NE(render_failure("x.geo.mustache", "// {{t}}: model\n", g).find("line break"), std::string::npos);
    EXPECT_NE(render_failure("x.txt.mustache", "{{t}}", g).find("no language"), std::string::npos);
}

TEST(TextEscape, TheRendererRefusesValuesThatJoinTheTextBesideThem) {
    // Each value is safe alone; beside a / it makes // or /*.
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"/2", "int x = 1/{{n}};\n"}, {"*2", "int x = 1/{{n}};\n"}, {"2/", "int x = {{n}}/2;\n"}, {"", "int x = 1/{{n}}/2;\n"}};
    for (const auto& [value, around] : cases) {
        TemplateContext context;
        context.set("n", value);
        EXPECT_NE(render_failure("x.hpp.mustache", around, context).find("comment delimiter"), std::string::npos) << value;
    }
    TemplateContext q;
    q.set("t", std::string("what?"));
    EXPECT_NE(render_failure("x.hpp.mustache", "// {{t}}?/\n", q).find("trigraph"), std::string::npos);
    // A section must end in the place it starts in, or what follows it has two places.
    TemplateContext rows;
    rows.set("rows", kainjow::mustache::data{kainjow::mustache::data::type::list});
    rows.set("n", std::string("1"));
    EXPECT_NE(render_failure("x.hpp.mustache", "{{#rows}}// {{/rows}}int x = {{n}};\n", rows).find("starts in a code"),
              std::string::npos);
}

// What the front end accepts as a title, every comment of every language
// carries; what it refuses gets a position and exit 2 (a SpecError).
std::string yaml_quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') out += std::string("\\") + c;
        else if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c == '\r') out += "\\r";
        else out += c;
    }
    // Written as YAML escapes: yaml-cpp reads the raw NEL and separators as line breaks.
    for (const auto& [raw, escape] : std::vector<std::pair<std::string, std::string>>{
             {"\xC2\x85", "\\u0085"}, {"\xE2\x80\xA8", "\\u2028"}, {"\xE2\x80\xAE", "\\u202E"}})
        for (std::size_t at; (at = out.find(raw)) != std::string::npos;) out.replace(at, raw.size(), escape);
    return out + "\"";
}

const char* const one_dof = "name: t\ntitle: TITLE\ndofs: [x]\npoles:\n  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100, label: LABEL}\n"
                            "  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}\n";

std::string with(std::string spec, const std::string& key, const std::string& value) {
    return spec.replace(spec.find(key), key.size(), value);
}

TEST(TextEscape, TheFrontEndRefusesExactlyWhatSomeCommentCannotCarry) {
    const std::vector<std::string> texts = {
        "plain title", "quotes \" and ' inside", "a \\ inside", "ends in \\", "ends in \\ ", "a ?\?/ trigraph", "a ?? b",
        "? ? apart", "closes */ it", "opens /* it", "// slashes", "50% <b>&amp;</b>", "`id` $(id)", "{{name}}", "日本語 🧲",
        "a\xE2\x80\xAE" "b", "a\xC2\x85" "b", "a\xE2\x80\xA8" "b", "tab\there"};
    const std::vector<std::pair<Language, Place>> comments = {
        {Language::cxx, Place::line_comment}, {Language::cxx, Place::block_comment}, {Language::octave, Place::line_comment},
        {Language::gmsh, Place::line_comment}, {Language::gmsh, Place::block_comment}, {Language::getdp, Place::line_comment},
        {Language::getdp, Place::block_comment}, {Language::html, Place::html}};
    int accepted = 0, refused = 0;
    for (const auto& t : texts) {
        for (const char* key : {"TITLE", "LABEL"}) {
            const std::string spec = with(with(one_dof, key, yaml_quoted(t)), key[0] == 'T' ? "LABEL" : "TITLE", "plain");
            bool front_end_accepts = true;
            try {
                (void)ambc::spec::read_spec_text(spec, "t.yaml");
            } catch (const ambc::SpecError& e) {
                front_end_accepts = false;
                ASSERT_FALSE(e.diagnostics().empty());
                EXPECT_GT(e.diagnostics().front().where.line, 0) << t;
                EXPECT_GT(e.diagnostics().front().where.column, 0) << t;
            }
            bool every_comment_carries = true;
            for (const auto& [language, place] : comments) {
                try {
                    (void)text::escape(language, place, t);
                } catch (const text::UnsafeText&) {
                    every_comment_carries = false;
                }
            }
            EXPECT_EQ(front_end_accepts, every_comment_carries) << key << ": " << t;
            (front_end_accepts ? accepted : refused) += 1;
        }
    }
    EXPECT_EQ(accepted, 2 * 9);
    EXPECT_EQ(refused, 2 * 10);
}

TEST(TextEscape, FileNamesAreShownInASafeFormAndInFullInTheJson) {
    EXPECT_EQ(text::shown_file_name("specs/radial8_fem.yaml"), "radial8_fem.yaml");
    EXPECT_EQ(text::shown_file_name("a+b-c.1.yaml"), "a+b-c.1.yaml");
    EXPECT_EQ(text::shown_file_name("dir/t\nsystem('id > PWNED.txt');\n%.yaml"), "t_system__id___PWNED.txt_____.yaml");
    EXPECT_EQ(text::shown_file_name("r\xC3\xA9sum\xC3\xA9.yaml"), "r_sum_.yaml");  // one '_' per character
    EXPECT_EQ(text::shown_file_name("x\xff.yaml"), "x_.yaml");
    EXPECT_EQ(text::json_string("x\xff\n.yaml"), "x\xEF\xBF\xBD\n.yaml");

    // A whole compile under a name that is neither one line nor UTF-8: every
    // generated file shows the safe form, the JSON report the full name.
    std::ifstream in(std::string(AMBC_SOURCE_DIR) + "/specs/quad4.yaml");
    std::stringstream quad4;
    quad4 << in.rdbuf();
    const std::string name = "dir/q\nnamespace evil {}\n\xff.yaml";
    const auto compilation = ambc::compile_actuator(ambc::spec::read_spec_text(quad4.str(), name));
    const auto files = ambc::generate_files(compilation);
    ASSERT_GE(files.size(), 2u);
    for (const auto& file : files) {
        SCOPED_TRACE(file.relative_path);
        const auto& path = file.relative_path;
        if (path.size() > 5 && path.substr(path.size() - 5) == ".json") {
            const auto json = nlohmann::json::parse(file.content);
            EXPECT_EQ(json["spec"].get<std::string>(), "q\nnamespace evil {}\n\xEF\xBF\xBD.yaml");
        } else {
            EXPECT_EQ(file.content.find("namespace evil"), std::string::npos);
            EXPECT_NE(file.content.find("from q_namespace_evil_____.yaml."), std::string::npos);
        }
    }
}

// radial8_fem's cross-section (specs/radial8_fem.yaml) under the issue's
// file name: the gmsh and GetDP files differ from the plain name's in their
// first line only, where the name is shown safe.
TEST(TextEscape, FemFilesUnderAHostileNameDifferOnlyInTheShownName) {
    std::ifstream in(std::string(AMBC_SOURCE_DIR) + "/specs/radial8_fem.yaml");
    std::stringstream spec;
    spec << in.rdbuf();
    const std::string hostile = "f\nSystemCall \"id > ${TMPDIR}_x\";\nx.yaml";
    const auto plain_section = ambc::fem::cross_section(ambc::spec::read_spec_text(spec.str(), "radial8_fem.yaml"));
    const auto hostile_section = ambc::fem::cross_section(ambc::spec::read_spec_text(spec.str(), hostile));
    ambc::fem::OperatingPoint point;
    point.label = "nominal";
    point.ampere_turns.assign(plain_section.pole_angles.size(), 200.0);
    const auto first_line_replaced = [](std::string file, const std::string& shown) {
        const auto end = file.find('\n');
        EXPECT_EQ(file.substr(0, 3 + shown.size() + 1), "// " + shown + ":");
        return file.substr(end);
    };
    const std::string shown = "f_SystemCall__id_____TMPDIR__x___x.yaml";
    const std::string geo = ambc::fem::geo_file(hostile_section, point, {});
    const std::string pro = ambc::fem::pro_file(hostile_section, point, 1e4);
    EXPECT_EQ(geo.find("SystemCall \""), std::string::npos);
    EXPECT_EQ(first_line_replaced(geo, shown), first_line_replaced(ambc::fem::geo_file(plain_section, point, {}), "radial8_fem.yaml"));
    EXPECT_EQ(first_line_replaced(pro, shown), first_line_replaced(ambc::fem::pro_file(plain_section, point, 1e4), "radial8_fem.yaml"));
}

// Output of a command run by the shell.
const std::vector<std::string> hostile_words = {"it's", "`touch MARKER`", "$(touch MARKER)", "a \\n b \\\\ \"q\"", "@x ${HOME}", "%s %d"};

// gnuplot prints each escaped string back as it was, and runs none of the
// backquoted commands (which it runs in a double-quoted string).
TEST(TextEscape, GnuplotReadsTheEscapedTextBack) {
    const fs::path dir = fs::temp_directory_path() / ("ambc-escape-test-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::string script = "set print '-'\n";
    for (const auto& word : hostile_words) script += "set title " + text::gnuplot_string(word) + "\nprint " + text::gnuplot_string(word) + "\n";
    std::ofstream(dir / "t.gp") << script;
    const int status = ambc::child_process::run_tool({{"gnuplot", "t.gp"}, dir, dir / "out.txt", "printing", 60, "", ""});
    std::ifstream in(dir / "out.txt");
    const std::string printed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string expected;
    for (const auto& word : hostile_words) expected += word + "\n";
    EXPECT_TRUE(ambc::child_process::succeeded(status)) << printed;
    EXPECT_EQ(printed, expected);
    EXPECT_FALSE(fs::exists(dir / "MARKER"));
    EXPECT_THROW(text::gnuplot_string("a\nshell"), text::UnsafeText);
    fs::remove_all(dir);
}

}  // namespace
