// `intrudermd figures`: tables and gnuplot scripts for the paper's figures, rendered to PNG and
// SVG when gnuplot is installed. Each figure is drawn in its own file (figures_*.cpp); the
// formats, the script's preamble and the rendering are shared (figure_script.cpp).
#include "intrudermd/analysis/figures.hpp"

#include <cstdlib>

#include "figure_script.hpp"
#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

bool gnuplot_available(const std::string& gnuplot) {
  const std::string cmd = gnuplot + " -e \"set terminal pngcairo; set terminal svg\" > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

FiguresResult make_figures(const std::vector<std::string>& args, const FiguresOptions& o) {
  std::vector<RunData> runs;
  for (const auto& d : expand_run_dirs(args)) runs.push_back(read_run(d));
  runs = pooled_runs(std::move(runs));
  // The fits drawn are analyze's: their errors (so the weights of the fits built on them, such
  // as the divergence's over the mobilities) come from resampling whole seeds.
  std::vector<ForceGroup> groups = force_groups(runs);
  for (ForceGroup& g : groups) resample_group_fits(g);
  const std::vector<TemperatureGroup> tgs = temperature_groups(runs);
  figure::Writer w(o);
  figure::fig1(w, groups);
  figure::fig2(w, groups);
  figure::fig3(w, groups);
  figure::fig3_boxes(w, groups);
  figure::fig4(w, groups, o.phi_J);
  figure::fig5(w, groups);
  figure::fig_ts(w, tgs);
  figure::fig_velocity(w, runs, tgs, groups);
  figure::fig_cloud(w, runs);
  figure::fig_structure(w, runs);

  FiguresResult res;
  res.figures = w.figures;
  res.gnuplot_found = o.render && gnuplot_available(o.gnuplot);
  if (res.gnuplot_found) figure::render(res.figures, o);
  return res;
}

}  // namespace imd::analysis
