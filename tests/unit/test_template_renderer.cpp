// The renderer's guards: a tag without a value, a value without a tag, and
// tags read through mustache's delimiter changes.
#include <gtest/gtest.h>

#include <stdexcept>

#include "emit/codegen/template_renderer.hpp"

namespace {

using ambc::emit::render_template_text;
using ambc::emit::TemplateContext;
using kainjow::mustache::data;

TemplateContext with_rows() {
    TemplateContext context;
    context.set("name", "radial8");
    data rows{data::type::list};
    for (const char* v : {"1", "2", "3"}) {
        data row;
        row.set("value", v);
        rows.push_back(row);
    }
    context.set("rows", rows);
    return context;
}

// (The escapes of each value's place: tests/unit/test_text_escape.cpp.)
TEST(TemplateRenderer, RendersThroughDelimiterChanges) {
    const std::string text = "{{name}} <{{{name}}}> = {{=<% %>=}}{{<%#rows%><%value%>,<%/rows%>}}<%={{ }}=%> {{name}}";
    EXPECT_EQ(render_template_text("t.hpp.mustache", text, with_rows()), "radial8 <radial8> = {{1,2,3,}} radial8");
}

TEST(TemplateRenderer, RefusesATagTheEmitterDidNotSet) {
    EXPECT_THROW(render_template_text("t.hpp.mustache", "{{name}} {{title}}", with_rows()), std::logic_error);
    // also behind a changed delimiter, and inside a section
    EXPECT_THROW(render_template_text("t.hpp.mustache", "{{=<% %>=}}<%title%>", with_rows()), std::logic_error);
    EXPECT_THROW(render_template_text("t.hpp.mustache", "{{#rows}}{{values}}{{/rows}} {{name}}", with_rows()), std::logic_error);
}

TEST(TemplateRenderer, RefusesAKeyNoTagUses) {
    try {
        render_template_text("t.hpp.mustache", "{{name}}", with_rows());  // rows set, never used
        FAIL() << "an unused key was accepted";
    } catch (const std::logic_error& e) {
        EXPECT_NE(std::string(e.what()).find("'rows'"), std::string::npos) << e.what();
    }
}

}  // namespace
