// The HTML report's figures as a designer reads them (issue 24): the polar
// load-capacity plot of many failure cases draws the worst ones and says
// which it draws; the dynamic stiffness leaves zero cross terms off its log
// axis instead of pinning them at 1e-300; plots are drawn at the column's
// width. html_report is a function of the JSON report: the cases here are the
// golden reports, changed where a spec would take long to solve.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "emit/report/html_report.hpp"

namespace {

using json = nlohmann::ordered_json;

json golden_report(const std::string& spec) {
    std::ifstream in(std::string(AMBC_SOURCE_DIR) + "/generated/" + spec + "/" + spec + ".json");
    return json::parse(in);
}

// The <figure>...</figure> whose caption holds `caption`.
std::string figure_with(const std::string& page, const std::string& caption) {
    const std::size_t at = page.find(caption);
    if (at == std::string::npos) return {};
    const std::size_t begin = page.rfind("<figure", at), end = page.find("</figure>", at);
    return page.substr(begin, end - begin);
}

// The series gnuplot drew (one <g id="gnuplot_plot_N"> each) and their titles.
std::vector<std::string> curve_titles(const std::string& figure) {
    std::vector<std::string> titles;
    const std::regex group("<g id=\"gnuplot_plot_[0-9]+[a-z]*\"[^>]*>\\s*<title>([^<]*)</title>");
    for (auto it = std::sregex_iterator(figure.begin(), figure.end(), group); it != std::sregex_iterator(); ++it)
        titles.push_back((*it)[1].str());
    return titles;
}

int svg_width(const std::string& figure) {
    std::smatch m;
    if (!std::regex_search(figure, m, std::regex("<svg[^>]*\\swidth=\"([0-9]+)")) ) return 0;
    return std::stoi(m[1].str());
}

TEST(HtmlReport, PolarLoadCapacityOfManyCasesDrawsTheWorstAndSaysWhich) {
    json report = golden_report("radial8");
    auto& cases = report["linearization"]["cases"];
    const json base = cases[0], failure = cases[1];
    ASSERT_TRUE(base["failed"].empty());
    // 99 feasible cases, the k-th failure a copy of coil 8's scaled by 1 - k/200:
    // the worst, case 98, at 0.51 of it.
    json many = json::array({base});
    for (int k = 1; k < 99; ++k) {
        json c = failure;
        const double scale = 1.0 - k / 200.0;
        c["failed"] = json::array({k});
        c["failed_coils"] = json::array({k});
        c["load_capacity"] = failure["load_capacity"].get<double>() * scale;
        for (auto& point : c["polar"]) point[1] = point[1].get<double>() * scale;
        many.push_back(c);
    }
    cases = many;
    const std::string page = ambc::emit::html_report(report);
    const std::string figure = figure_with(page, "Largest force in each direction before any leg");
    ASSERT_FALSE(figure.empty());
    const auto titles = curve_titles(figure);
    ASSERT_EQ(titles.size(), 10u);
    EXPECT_EQ(titles[0], "failed: none");
    EXPECT_EQ(titles[1], "worst of all 99 cases");
    // The eight least capacities: cases 98 down to 91.
    for (int k = 98, t = 2; k >= 91; --k, ++t) EXPECT_EQ(titles[static_cast<std::size_t>(t)], fmt::format("failed: {0} (pole {0})", k));
    EXPECT_NE(figure.find("10 curves for 99 feasible cases"), std::string::npos);
    EXPECT_EQ(figure.find("one curve per"), std::string::npos);
    EXPECT_NE(figure.find(fmt::format("from {:.4g} N", failure["load_capacity"].get<double>() * 0.51)), std::string::npos);
}

TEST(HtmlReport, PolarLoadCapacityOfFewCasesDrawsEveryOne) {
    const std::string page = ambc::emit::html_report(golden_report("radial8"));
    const std::string figure = figure_with(page, "Largest force in each direction before any leg");
    EXPECT_EQ(curve_titles(figure).size(), 4u);
    EXPECT_NE(figure.find("one curve per case"), std::string::npos);
}

TEST(HtmlReport, DynamicStiffnessLeavesZeroCrossTermsOffItsLogAxis) {
    json report = golden_report("radial8_iron");
    // The case: cross terms exactly zero (here round-off of zero, 1e-14 of the direct terms).
    for (auto& response : report["bode"]["responses"]) {
        const std::string title = response["output"].get<std::string>() + " / " + response["input"].get<std::string>();
        if (title == "F_x / y")
            for (auto& m : response["magnitude"]) m = 0.0;
    }
    const std::string page = ambc::emit::html_report(report);
    const std::string figure = figure_with(page, "Dynamic stiffness: the force per displacement");
    ASSERT_FALSE(figure.empty());
    // (gnuplot's enhanced text takes F_x's underscore for a subscript: its title reads Fx)
    EXPECT_EQ(curve_titles(figure), (std::vector<std::string>{"Fx / x", "Fy / y"}));
    EXPECT_NE(figure.find("Not drawn, zero at every frequency (below 1e-9 of the largest): F_x / y and F_y / x."),
              std::string::npos);
    // The log axis spans the curves drawn, not 1e-300 (gnuplot writes the exponent of each tick).
    EXPECT_EQ(figure.find("-300"), std::string::npos);
}

TEST(HtmlReport, PlotsAreDrawnAtTheColumnsWidth) {
    const std::string page = ambc::emit::html_report(golden_report("radial8_iron"));
    int plots = 0;
    for (std::size_t at = page.find("<figure class='plot'"); at != std::string::npos; at = page.find("<figure class='plot'", at + 1)) {
        const std::string figure = page.substr(at, page.find("</figure>", at) - at);
        EXPECT_GE(svg_width(figure), 800) << figure.substr(0, 300);
        ++plots;
    }
    EXPECT_GE(plots, 4);
    EXPECT_NE(page.find("figure.plot svg { max-width: 100%; height: auto; }"), std::string::npos);
}

}  // namespace
