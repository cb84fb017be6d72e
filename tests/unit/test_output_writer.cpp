// Files ambc writes one by one (`ambc fem`'s, `report --html`) carry a
// fingerprint of their content, the proof that a later run may replace them
// (emit/io/output_writer.hpp): ambc's own unchanged file is replaced, anything
// else there is refused and left as it was (issue 24: a user's model.geo was
// replaced silently).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "emit/io/output_writer.hpp"

namespace {

namespace fs = std::filesystem;
using ambc::emit::Fingerprint;

struct Folder {
    fs::path path = fs::temp_directory_path() / ("ambc_output_writer_" + std::to_string(::getpid()));
    Folder() {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Folder() { fs::remove_all(path); }
};

std::string text_of(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string refusal(const fs::path& p, const std::string& content, Fingerprint style) {
    try {
        ambc::emit::write_owned_file(p, content, style);
        return "(written)";
    } catch (const std::runtime_error& e) {
        return e.what();
    }
}

TEST(OwnedFiles, OwnFileIsReplacedAndOnlyThat) {
    const Folder dir;
    for (const auto style : {Fingerprint::line_comment, Fingerprint::markup_comment, Fingerprint::json_member}) {
        const fs::path file = dir.path / "out.txt";
        fs::remove(file);
        const std::string first = style == Fingerprint::json_member ? "{\n  \"a\": 1\n}\n" : "first\n";
        const std::string second = style == Fingerprint::json_member ? "{\n  \"a\": 2\n}\n" : "second\n";
        ambc::emit::write_owned_file(file, first, style);
        const std::string head = first.substr(0, first.find_first_of("1t") + 1);  // "{\n  \"a\": 1" or "first"
        EXPECT_EQ(text_of(file).rfind(head, 0), 0u) << text_of(file);
        ambc::emit::write_owned_file(file, second, style);  // its own: replaced
        const std::string written = text_of(file);
        EXPECT_NE(written.find(style == Fingerprint::json_member ? "\"a\": 2" : "second"), std::string::npos);
        // Edited since: refused, unchanged.
        write_text(file, written + "x");
        EXPECT_NE(refusal(file, first, style).find("edited since ambc wrote it"), std::string::npos);
        EXPECT_EQ(text_of(file), written + "x");
    }
    // JSON stays JSON: the fingerprint is its last member.
    const fs::path json = dir.path / "fem.json";
    ambc::emit::write_owned_file(json, "{\n  \"spec\": \"x.yaml\",\n  \"n\": [1, 2]\n}\n", Fingerprint::json_member);
    const std::string text = text_of(json);
    EXPECT_EQ(text.substr(0, text.find("\"ambc_fingerprint\"")), "{\n  \"spec\": \"x.yaml\",\n  \"n\": [1, 2],\n  ");
    EXPECT_EQ(text.substr(text.size() - 4), "\"\n}\n");
    const auto parsed = nlohmann::json::parse(text);
    EXPECT_EQ(parsed["n"], nlohmann::json::array({1, 2}));
    EXPECT_EQ(parsed["ambc_fingerprint"].get<std::string>().size(), 16u);
}

TEST(OwnedFiles, SomeoneElsesFileIsRefused) {
    const Folder dir;
    const fs::path geo = dir.path / "model.geo";
    write_text(geo, "// my own model\n");
    EXPECT_NE(refusal(geo, "Point(1) = {0, 0, 0};\n", Fingerprint::line_comment).find("a file ambc did not write is there"),
              std::string::npos);
    EXPECT_EQ(text_of(geo), "// my own model\n");
    // A fingerprint line copied from another file proves nothing.
    ambc::emit::write_owned_file(dir.path / "a.geo", "a\n", Fingerprint::line_comment);
    const std::string a = text_of(dir.path / "a.geo");
    write_text(geo, "mine\n" + a.substr(a.find("// ambc fingerprint")));
    EXPECT_NE(refusal(geo, "x\n", Fingerprint::line_comment).find("did not write"), std::string::npos);
    // Not a regular file.
    fs::create_directory(dir.path / "model.pro");
    EXPECT_NE(refusal(dir.path / "model.pro", "x\n", Fingerprint::line_comment).find("it is a directory"), std::string::npos);
    // Nothing left of the attempts but what was there.
    for (const auto& entry : fs::directory_iterator(dir.path))
        EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

}  // namespace
