#include "emit/gnuplot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ambc::emit {

namespace {

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return out + "\"";
}

}  // namespace

std::string plot_svg(const Plot& plot, int width, int height) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("ambc-plot-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ostringstream script;
    script << fmt::format("set terminal svg size {},{} font 'sans,11' background rgb 'white'\n", width, height);
    script << "set output " << quoted((dir / "plot.svg").string()) << "\n";
    script << "set title " << quoted(plot.title) << "\nset grid\nset key outside bottom center horizontal\n";
    if (plot.polar) {
        script << "set polar\nset angles radians\nset size square\nunset border\nunset xtics\nunset ytics\n"
                  "set grid polar\nset rtics\n";
    } else {
        script << "set xlabel " << quoted(plot.x_label) << "\nset ylabel " << quoted(plot.y_label) << "\n";
    }
    if (plot.log_x) script << "set logscale x\n";
    script << plot.extra << "\n";
    std::string plot_command = "plot ";
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
        const fs::path data = dir / fmt::format("series{}.dat", k);
        std::ofstream out(data);
        for (const auto& [x, y] : plot.series[k].points) out << fmt::format("{:.17g} {:.17g}\n", x, y);
        plot_command += (k ? ", " : "") + quoted(data.string()) + " using 1:2 with " + plot.series[k].style +
                        " title " + quoted(plot.series[k].title);
    }
    script << plot_command << "\nunset output\n";
    const fs::path script_path = dir / "plot.gp";
    std::ofstream(script_path) << script.str();
    const std::string command = "gnuplot " + quoted(script_path.string()) + " 2> " + quoted((dir / "err.txt").string());
    const int rc = std::system(command.c_str());
    std::ifstream svg_in(dir / "plot.svg");
    std::ostringstream svg;
    svg << svg_in.rdbuf();
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    if (rc != 0 || svg.str().find("<svg") == std::string::npos)
        throw std::runtime_error("gnuplot failed to draw '" + plot.title + "' (is gnuplot installed?)");
    // Drop the XML prolog and doctype so the SVG can sit inline in HTML.
    const std::string text = svg.str();
    return text.substr(text.find("<svg"));
}

}  // namespace ambc::emit
