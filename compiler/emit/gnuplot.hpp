// Plots for the design report, drawn by gnuplot as SVG text.
#pragma once

#include <string>
#include <vector>

namespace ambc::emit {

struct PlotSeries {
    std::string title;
    std::vector<std::pair<double, double>> points;
    std::string style = "lines lw 2";  // gnuplot "with" clause
};

struct Plot {
    std::string title;
    std::string x_label, y_label;
    std::vector<PlotSeries> series;
    bool polar = false;       // points are (angle [rad], radius)
    bool log_x = false;
    std::string extra;        // further gnuplot commands (e.g. "set yrange [-180:0]")
};

// Runs gnuplot (svg terminal) in a temporary directory and returns the <svg>
// element. Throws std::runtime_error when gnuplot is missing or fails.
std::string plot_svg(const Plot& plot, int width = 560, int height = 400);

}  // namespace ambc::emit
