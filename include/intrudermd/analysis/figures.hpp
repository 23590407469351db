#pragma once
// The paper's figures from run outputs: for every figure a plain data table (.dat, whitespace
// columns, gnuplot `index` blocks) and a gnuplot script (.gp) in one directory, then gnuplot run
// on each script when it is installed, once for the PNG (pngcairo) and once for the SVG (svg):
// `gnuplot NAME.gp` draws NAME.png, `gnuplot -e "fmt='svg'" NAME.gp` NAME.svg. The tables are
// the figures' numbers, so a figure can be redrawn with any tool; the fits drawn are the ones
// `analyze` reports.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace imd::analysis {

struct FiguresOptions {
  std::string out = "figures";
  bool render = true;  // run gnuplot when found
  std::string gnuplot = "gnuplot";
  double phi_J = 0.48;  // the fixed phi_J of Fig. 4
};

struct Figure {
  std::string name;                 // e.g. fig3_phi0.1 (the .gp, .png and .svg share it)
  std::string caption;              // one line: what is drawn, and what a log axis leaves out
  std::vector<std::string> tables;  // data files written, relative to out
  bool rendered = false;            // a non-empty PNG and SVG were produced
  std::string error;                // gnuplot's complaint when rendering failed
  std::string warnings;             // what gnuplot printed while rendering succeeded (none expected)
};

struct FiguresResult {
  std::vector<Figure> figures;
  bool gnuplot_found = false;
};

// Arguments: run or sweep directories (expand_run_dirs). Writes into o.out (created).
// Figures: fig1 (grains within the field radius, aligned ones highlighted) per (phi, k) for the
// forces nearest the paper's 10 and 600; fig2 V(t) per (phi, k); fig3 V_s(F) per phi, every k,
// with the crossover fits and their asymptotes; fig3_boxes V_s(F) and its local slope per box length
// Lx for each box family (box_families: same phi, k, xi and cross-section, two or more Lx); fig4 1/mu_m(phi) per k with the divergence fits;
// fig5 d_rms(t) and its local exponent per (phi, k) (the paper's forces 50, 100, 400, 1500, 2500
// when all present); ts_xi T_s(xi) per temperature group with the fit and xi^(4/3); the grains'
// velocity distribution against the Gaussian. A figure whose data are absent is not written.
FiguresResult make_figures(const std::vector<std::string>& args, const FiguresOptions& o = {});

// Whether `gnuplot` runs here and has the pngcairo and svg terminals.
bool gnuplot_available(const std::string& gnuplot = "gnuplot");

// Fig. 1's drift-alone expectation.
// The fraction of velocities u = g + v e_x within `cone` (radians, below pi/2) of +x, g isotropic
// Gaussian with variance T per component: the lab frame's expectation when the grains' COM
// drifts at v and nothing else orders them. u is aligned when u_x > 0 and its transverse part,
// Rayleigh distributed with P(u_perp < a) = 1 - exp(-a^2 / 2T), is below u_x tan(cone):
//   f = int_0^inf N(x; v, T) [1 - exp(-(x tan cone)^2 / 2T)] dx
//     = Phi(m) - cos(cone) exp(-m^2 sin^2(cone) / 2) Phi(m cos cone),   m = v / sqrt(T),
// the Gaussian integral done in closed form (Phi the normal CDF). v = 0 gives (1 - cos cone)/2.
double drift_aligned_fraction(double v, double T, double cone);

// Fig. 1's steady-window estimate of the lab-frame aligned fraction. The COM-frame velocities
// `com` around the intruder (one field file) are taken as stationary over the window, and shifted
// at each series row t >= t_from (seed_NNN.csv: t, V_x) by the grains' lab COM velocity
//   v_g(t) = (F t - m_int V_x(t)) / (N + m_int)
// along +x (the total momentum is F t; m_int = k^3, N the grains). `aligned` is the mean over the
// rows of the share of com + v_g e_x within `cone` of +x; `drift_alone` the mean over the same
// rows of drift_aligned_fraction(v_g(t), T, cone). NaN (rows 0) when no row is in the window.
struct SteadyLabFraction {
  double aligned = std::numeric_limits<double>::quiet_NaN();
  double drift_alone = std::numeric_limits<double>::quiet_NaN();
  std::size_t rows = 0;
};
SteadyLabFraction steady_lab_fraction(const std::vector<std::array<double, 3>>& com,
                                      const std::vector<double>& t, const std::vector<double>& V_x,
                                      double t_from, double force, double m_int, double grains, double T,
                                      double cone);

}  // namespace imd::analysis
