// Plots for the design report, drawn by gnuplot as SVG text.
//
// Every series of a figure gets its own colour, dash pattern and marker
// shape (markers at staggered points), so that curves lying on top of each
// other stay visible; every axis carries one quantity with one unit.
#pragma once

#include <string>
#include <vector>

#include "emit/codegen/text_escape.hpp"  // escape_html

namespace ambc::emit {

struct PlotSeries {
    std::string title;
    std::vector<std::pair<double, double>> points;
    std::string unit;  // of the y values (the radius, for a polar plot): must be the y axis's
};

// A horizontal line across a plot (e.g. a zone limit), labelled at its left end.
struct PlotLevel {
    double y = 0.0;
    std::string label;
};

struct Plot {
    std::string title;
    std::string x_label, x_unit;  // drawn as "x_label [x_unit]"
    std::string y_label, y_unit;  // (for a polar plot: the radius)
    std::vector<PlotSeries> series;
    std::vector<PlotLevel> levels;
    bool polar = false;       // points are (angle [rad], radius)
    bool log_x = false;
    std::string extra;        // further gnuplot commands (e.g. "set yrange [-180:0]")
};

// "label [unit]".
std::string axis_label(const std::string& label, const std::string& unit);

// Runs gnuplot (svg terminal) in a temporary directory and returns the <svg>
// element. Throws std::runtime_error when gnuplot is missing or fails, or when
// a series' unit is not its axis's.
std::string plot_svg(const Plot& plot, int width = 560, int height = 400);

// The <figure> round a plot: the SVG and its caption, with the axes' labels
// and each series' unit as data attributes (the report's screenshot test
// checks them against what is drawn).
std::string plot_figure(const Plot& plot, const std::string& caption, int width = 560, int height = 400);

}  // namespace ambc::emit
