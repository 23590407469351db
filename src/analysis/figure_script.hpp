#pragma once
// Internal to src/analysis: what every figure of `intrudermd figures` shares. The number and
// label formats, the gnuplot script's preamble (one script draws the PNG or the SVG), the quoting
// of gnuplot strings, the note for values a log axis cannot show, the writer of the tables and
// scripts, and the rendering of each script by gnuplot.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/analysis/figures.hpp"

namespace imd::analysis::figure {

// "%.10g", NaN for a value that is not finite (gnuplot reads it as missing).
std::string num(double v);
// Short labels for file names and keys: 0.1, 0.465, 2500.
std::string tag(double v, int digits = 4);
// phi to 3 digits: 0.09999 is 0.1.
std::string phi_tag(double phi);
// ", box 30 × 15 × 15" for titles.
std::string box_title(const Box& b);
// Colours by curve index, distinguishable in print.
const char* colour(std::size_t i);

// A gnuplot string: single quotes, a quote inside doubled ('' is gnuplot's escape).
std::string quoted(const std::string& text);
// Text whose _ ^ { } @ & ~ are characters, not gnuplot's enhanced-text markup (file names).
std::string literal(const std::string& text);
// A gnuplot string that may hold line breaks: double quotes, \n for each break.
std::string quoted_lines(const std::string& text);

// The points of a series a log axis leaves out (a value <= 0 or not finite), for a note on the
// figure: "2 points of k = 3 with V_s ≤ 0 (F = 3, 30)"; empty when there are none.
std::string hidden_points_note(const std::string& series, const std::string& quantity,
                               const std::vector<double>& x, const std::vector<double>& y);
// The notes of a figure in one line: "not shown on the log axes: note1; note2" (empty: none).
std::string hidden_points_line(const std::vector<std::string>& notes);

// Fixed top and bottom margins for the panels of a multiplot, so that panels whose keys below (or
// titles) differ in height keep their axes aligned: room for `title_lines` of panel title and
// `key_rows` of a key below in the ',10' font.
std::string panel_margins(int title_lines, std::size_t key_rows);

// The canvas of a figure in pixels (the SVG has the same size).
struct Canvas {
  int width = 1000, height = 700;
};

// The preamble of NAME.gp: `gnuplot NAME.gp` writes NAME.png, `gnuplot -e "fmt='svg'" NAME.gp`
// writes NAME.svg, and `-e "out='FILE'"` another file name.
std::string preamble(const std::string& name, const std::string& caption, const Canvas& canvas);

// Writes the tables and the scripts into the figure directory (atomically) and keeps the list of
// figures written.
class Writer {
 public:
  explicit Writer(const FiguresOptions& o);
  void table(Figure& f, const std::string& file, const std::string& text);
  void script(Figure& f, const std::string& body, const Canvas& canvas = {});
  std::vector<Figure> figures;

 private:
  const FiguresOptions& o_;
};

// The formats each script is rendered to.
inline const std::vector<std::string> kFormats{"png", "svg"};

// Runs gnuplot on every figure's script once per format, each image written under a private
// temporary name and renamed into place when gnuplot succeeded. Fills rendered, error and warnings.
void render(std::vector<Figure>& figures, const FiguresOptions& o);

// The figures, one function each: Fig. 1 (figures_field.cpp), Figs. 2 and 5 (figures_time.cpp),
// Figs. 3 and 4 (figures_force.cpp), T_s(xi) and the velocity distribution (figures_grains.cpp).
void fig1(Writer& w, const std::vector<ForceGroup>& groups);
void fig2(Writer& w, const std::vector<ForceGroup>& groups);
void fig3(Writer& w, const std::vector<ForceGroup>& groups);
void fig3_boxes(Writer& w, const std::vector<ForceGroup>& groups);
void fig4(Writer& w, const std::vector<ForceGroup>& groups, double phi_J);
void fig5(Writer& w, const std::vector<ForceGroup>& groups);
void fig_ts(Writer& w, const std::vector<TemperatureGroup>& tgs);
void fig_velocity(Writer& w, const std::vector<RunData>& runs, const std::vector<TemperatureGroup>& tgs,
                  const std::vector<ForceGroup>& groups);
// The cloud around the intruder (figures_cloud.cpp): a map and an axial profile per run with an
// ensemble_cloud.csv.
void fig_cloud(Writer& w, const std::vector<RunData>& runs);
// The grains' structure against time (figures_structure.cpp): one figure per box and intruder
// with the runs that have msd_ensemble.csv or crystal_ensemble.csv.
void fig_structure(Writer& w, const std::vector<RunData>& runs);

// File names from base names, the box appended only where one base name has runs in two or more
// boxes: an analysis of one box keeps the names REPORT.md links to.
std::vector<std::string> file_names(const std::vector<std::pair<std::string, Box>>& items);
// Per force group: "fig<n>_phi<phi>_k<k>", with the box where needed.
std::vector<std::string> group_names(const std::string& fig, const std::vector<ForceGroup>& groups);

}  // namespace imd::analysis::figure
