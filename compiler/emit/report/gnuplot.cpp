#include "emit/report/gnuplot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <memory>
#include <stdexcept>

#include "child_process.hpp"
#include "interruption.hpp"

namespace ambc::emit {

namespace {

// A gnuplot string constant: single-quoted, which gnuplot runs no
// `backquoted` command in (it does in double quotes).
std::string quoted(const std::string& s) { return text::gnuplot_string(s); }

constexpr const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
// Filled circle, filled square, filled triangle, filled diamond, inverted
// triangle, then the open shapes: ten series, ten shapes.
constexpr int markers[] = {7, 5, 9, 13, 11, 6, 4, 8, 12, 10};

// Colour, dash pattern and marker all differ from series to series, and the
// markers of one series sit between those of the next: two curves on top of
// each other show both dash patterns and both marker shapes.
std::string style(std::size_t k, std::size_t points) {
    const std::size_t interval = std::max<std::size_t>(1, points / 12) + k;
    return fmt::format("linespoints lw 2 lc rgb '{}' dt {} pt {} ps 0.9 pi {}", colours[k % std::size(colours)], k % 5 + 1,
                       markers[k % std::size(markers)], interval);
}

}  // namespace

std::string axis_label(const std::string& label, const std::string& unit) {
    return unit.empty() ? label : label + " [" + unit + "]";
}

std::string plot_svg(const Plot& plot, int width, int height) {
    for (const auto& series : plot.series)
        if (series.unit != plot.y_unit)
            throw std::runtime_error("plot '" + plot.title + "': series '" + series.title + "' is in " + series.unit +
                                     ", its axis in " + plot.y_unit);
    namespace fs = std::filesystem;
    // A folder of its own (two reports drawn at once must not share one),
    // removed on the way out and, through interruption.hpp, on a signal.
    std::string pattern = (fs::temp_directory_path() / "ambc-plot-XXXXXX").string();
    std::unique_ptr<interruption::Cleanup> remove_on_signal;
    {
        auto lock = interruption::hold();
        if (::mkdtemp(pattern.data()) == nullptr)
            throw std::runtime_error("cannot make a temporary folder for gnuplot in " + fs::temp_directory_path().string());
        remove_on_signal = std::make_unique<interruption::Cleanup>([pattern] {
            std::error_code ignored;
            fs::remove_all(pattern, ignored);
        });
    }
    const fs::path dir = pattern;
    std::ostringstream script;
    script << fmt::format("set encoding utf8\nset terminal svg size {},{} font 'sans,11' background rgb 'white'\n", width, height);
    script << "set output " << quoted((dir / "plot.svg").string()) << "\n";
    script << "set title " << quoted(plot.title) << "\nset grid\nset key outside bottom center horizontal\n";
    if (plot.polar) {
        // Angles in degrees on the rim, the radius in its unit on the ticks.
        script << "set polar\nset angles degrees\nset size square\nunset border\nunset xtics\nunset ytics\n"
                  "set grid polar 30\nset ttics 0,30 format \"%g°\" font \",10\"\n"
                  "set rtics format \"%g " << plot.y_unit << "\" font \",9\"\n"
                  "set rlabel " << quoted(axis_label(plot.y_label, plot.y_unit)) << "\n";
        // The radius axis a little beyond the largest radius, and x and y
        // fixed to it: autoscaled to the data, they would cut the rim and its
        // angle labels off wherever no curve reaches the rim.
        double largest = 0.0;
        for (const auto& series : plot.series)
            for (const auto& point : series.points) largest = std::max(largest, point.second);
        const double rim = largest > 0.0 ? 1.15 * largest : 1.0;
        script << fmt::format("set rrange [0:{0:.6g}]\nset xrange [-{0:.6g}:{0:.6g}]\nset yrange [-{0:.6g}:{0:.6g}]\n", rim);
    } else {
        script << "set xlabel " << quoted(axis_label(plot.x_label, plot.x_unit)) << "\nset ylabel "
               << quoted(axis_label(plot.y_label, plot.y_unit)) << "\n";
    }
    if (plot.log_x) script << "set logscale x\n";
    for (const auto& level : plot.levels) {
        script << fmt::format("set arrow from graph 0, first {0:.17g} to graph 1, first {0:.17g} nohead lc rgb '#777777' dt 3 lw 1 back\n",
                              level.y);
        script << fmt::format("set label {} at graph 0.01, first {:.17g} offset 0,0.55 textcolor rgb '#555555' font ',9'\n",
                              quoted(level.label), level.y);
    }
    script << plot.extra << "\n";
    std::string plot_command = "plot ";
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
        const fs::path data = dir / fmt::format("series{}.dat", k);
        std::ofstream out(data);
        for (const auto& [x, y] : plot.series[k].points)
            out << fmt::format("{:.17g} {:.17g}\n", plot.polar ? x * 57.295779513082320876798 : x, y);
        plot_command += (k ? ", " : "") + quoted(data.string()) + " using 1:2 with " +
                        style(k, plot.series[k].points.size()) + " title " + quoted(plot.series[k].title);
    }
    script << plot_command << "\nunset output\n";
    const fs::path script_path = dir / "plot.gp";
    std::ofstream(script_path) << script.str();
    interruption::test_point("plotting");
    // No shell: gnuplot reads its script from a file of ambc's, so nothing
    // of a title or a path is ever a command line.
    int status = 0;
    std::string failure;
    try {
        status = child_process::run_tool({{"gnuplot", "plot.gp"}, dir, dir / "err.txt", "drawing '" + plot.title + "'", 120,
                                          " (Debian package gnuplot-nox, scripts/install-deps.sh)", ""});
    } catch (const std::runtime_error& e) {
        failure = e.what();
    }
    std::ifstream svg_in(dir / "plot.svg");
    std::ostringstream svg;
    svg << svg_in.rdbuf();
    const std::string said = child_process::tail_of(dir / "err.txt", 6);
    {
        auto lock = interruption::hold();
        std::error_code ignored;
        fs::remove_all(dir, ignored);
        remove_on_signal.reset();
    }
    if (!failure.empty()) throw std::runtime_error("gnuplot failed to draw '" + plot.title + "': " + failure);
    if (!child_process::succeeded(status) || svg.str().find("<svg") == std::string::npos)
        throw std::runtime_error("gnuplot failed to draw '" + plot.title + "' (" + child_process::status_text(status) + ")" + said);
    // Drop the XML prolog and doctype so the SVG can sit inline in HTML.
    const std::string text = svg.str();
    return text.substr(text.find("<svg"));
}

std::string plot_figure(const Plot& plot, const std::string& caption, int width, int height) {
    std::string units;
    for (std::size_t k = 0; k < plot.series.size(); ++k) units += (k ? "|" : "") + plot.series[k].unit;
    const std::string x = plot.polar ? std::string() : axis_label(plot.x_label, plot.x_unit);
    return "<figure class='plot' data-x-label='" + escape_html(x) + "' data-y-label='" +
           escape_html(axis_label(plot.y_label, plot.y_unit)) + "' data-series-units='" + escape_html(units) + "'>" +
           plot_svg(plot, width, height) + "<figcaption>" + caption + "</figcaption></figure>";
}

}  // namespace ambc::emit
