#pragma once
// Analysis of run outputs: fits with standard errors and confidence intervals (GSL), steady-state
// detection with block-averaged errors, local exponents of d_rms(t), and the `analyze` command.
//
// Conventions. Every Estimate carries value, standard error and a two-sided confidence interval
// at FitOptions::level (default 95%). Weighted fits take per-point standard errors `se`; with
// absolute_sigma (the default) they are taken as the errors (covariance (J^T W J)^-1); otherwise the
// covariance is scaled by chi2/dof and the Student t quantile of the fit's dof is used. With
// absolute errors that are seed standard errors (FitOptions::point_dof given), an interval takes
// the Student t quantile of its Welch-Satterthwaite dof: the estimate is, to first order, a linear
// combination sum_i g_i y_i of the points, its variance parts v_i = g_i^2 se_i^2 each carry the
// point's dof (seeds - 1), nu = (sum v_i)^2 / sum (v_i^2 / dof_i), capped at dof_cap (points that
// share their seeds: n - 1 for the n seeds). Absolute errors without point dof are taken as known
// (normal quantile, infinite dof). An empty `se` means unit weights and forces the scaled mode. Intervals of positive scale
// parameters (F_cross, V_cross, C) are computed on their logarithm, so they stay positive.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace imd::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Estimate {
  double value = kNaN, se = kNaN, lo = kNaN, hi = kNaN;
  // The degrees of freedom of the interval's Student t quantile; infinite for a normal quantile;
  // NaN where the interval is not value +- quantile se (percentiles, fixed values).
  double dof = kNaN;
  bool contains(double v) const { return lo <= v && v <= hi; }
};

struct FitQuality {
  double chi2 = kNaN;
  int dof = 0;
  double p_value = kNaN;  // P(chi2_dof >= chi2); meaningful with absolute errors
};

struct FitOptions {
  double level = 0.95;
  bool absolute_sigma = true;
  // Per point (in the order of the fit's arguments): the dof of its standard error, seeds - 1.
  // Empty: the errors are known (normal quantiles with absolute_sigma).
  std::vector<double> point_dof;
  double dof_cap = INFINITY;  // points sharing n seeds: n - 1
};

// --- straight line y = a + b x and weighted mean (linear least squares by QR) --------------------
struct LineFit {
  bool ok = false;
  Estimate intercept, slope;
  FitQuality q;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se,
                 const FitOptions& o = {});
// Weighted mean; q.p_value tests the hypothesis that all points share one value.
struct MeanFit {
  bool ok = false;
  Estimate mean;
  FitQuality q;
};
MeanFit weighted_mean(const std::vector<double>& y, const std::vector<double>& se, const FitOptions& o = {});

// --- power law y = A x^beta (weighted nonlinear least squares; x > 0, y > 0 for the start) ----
struct PowerLawFit {
  bool ok = false;
  Estimate A, beta;
  FitQuality q;
};
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& se, const FitOptions& o = {});

// --- two-regime V_s(F): smooth crossover between two power laws --------------------------------
//   V = Vc [ (F/Fc)^(-s a1) + (F/Fc)^(-s a2) ]^(-1/s),   a1 > a2,
// V -> Vc (F/Fc)^a1 for F << Fc and Vc (F/Fc)^a2 for F >> Fc: the asymptotes meet at (Fc, Vc).
// The sharpness s is fixed (default 2). With fix_exponents, a1, a2 are held at small_exp,
// large_exp (1, 1/2: Stokes and the paper's F^(1/2)) and only Fc, Vc are fitted.
double crossover_model(double F, double Fc, double Vc, double a1, double a2, double s);
struct CrossoverOptions : FitOptions {
  double sharpness = 2.0;
  bool fix_exponents = false;
  double small_exp = 1.0, large_exp = 0.5;
};
struct CrossoverFit {
  bool ok = false;
  Estimate small_exponent, large_exponent, F_cross, V_cross;
  double sharpness = kNaN;
  // The asymptotes V ~ c1 F^a1 (small F) and V ~ c2 F^a2 (large F), c = Vc Fc^(-a), errors by
  // the delta method. With a1 = 1 (fixed), c1 = 1/a of V = F/a is the mobility seen by the
  // crossover form; with a2 = 1/2, c2 = b of V = b F^(1/2).
  Estimate small_prefactor, large_prefactor;
  bool cross_in_range = false;  // Fc inside [min F, max F] of the data
  FitQuality q;
};
CrossoverFit fit_crossover(const std::vector<double>& F, const std::vector<double>& V,
                           const std::vector<double>& se, const CrossoverOptions& o = {});

// --- mobility mu_m = dV/dF at F -> 0 ------------------------------------------------------------
// The linear regime is the largest set of smallest-F points (F > 0, sorted) consistent with
// V = mu F: the through-origin weighted fit has chi2 p-value >= alpha and, with 3 or more points,
// the log-log slope's CI contains 1. mu is the weighted through-origin fit over that set.
struct MobilityOptions : FitOptions {
  double alpha = 0.05;
  std::size_t min_points = 2;
};
struct MobilityFit {
  bool found = false;  // false: no set of min_points smallest-F points is linear (e.g. creep)
  Estimate mu;
  std::size_t n_linear = 0;
  double F_max_linear = kNaN;
  Estimate slope;  // log-log exponent over the linear set (3 or more points)
  FitQuality q;
};
MobilityFit fit_mobility(const std::vector<double>& F, const std::vector<double>& V,
                         const std::vector<double>& se, const MobilityOptions& o = {});

// --- creep: a critical force in V_s(F) -----------------------------------------------------------
// Below a critical force F_c the intruder is held (V_s = 0), above it moves. Terms, with z = 2:
//   stuck:  |V_s| <= z se (consistent with zero at the precision of the data; a creep slower than
//           z se is not excluded, so "stuck" is a statement about the error bar, not V_s = 0);
//   moving: V_s > z se.
// The moving run is the longest set of largest forces that are all moving; F_moving is its
// smallest force (NaN if the largest force is not moving: F_c lies above the data). F_stuck is
// the largest stuck force below F_moving. The bracket is F_stuck < F_c <= F_moving. Points below
// F_moving that are moving, or significantly negative, do not move the bracket; they are counted
// in `outliers` (with z = 2 one stuck point in 22 is an outlier by chance; more say the curve is
// noisy or not monotone). A stuck point that noise lifts above z se just below F_c starts the
// moving run early (F_moving too small by one force): the bracket is as good as the error bars.
// linear: V = mu F through the origin over every point F <= F_moving, its chi2 p-value. A small
// p says the jump from the stuck points to F_moving is not a small mobility seen through noise.
// creep: some force below the moving run is stuck, and either nothing moves or the linear law is
// rejected (p < alpha). A Stokes curve whose smallest force is lost in the noise is not creep.
// The fit V = A (F - F_c)^beta (F > F_c) over the moving run, 3 or more points: weighted least
// squares in (F_c, beta, ln A), F_c free (a moving point at or below it is predicted 0, so the
// data keep it below the moving run), started from a grid below min(moving F); Wald intervals (normal
// quantiles with absolute errors), A's on its logarithm.
double creep_model(double F, double F_c, double A, double beta);
struct CriticalOptions : FitOptions {
  double z = 2.0;
  double alpha = 0.05;
};
struct CriticalForce {
  bool creep = false;
  double F_stuck = kNaN, F_moving = kNaN;
  std::size_t stuck = 0, moving = 0, outliers = 0;  // moving: points in the moving run
  FitQuality linear;
  bool fit_ok = false;
  Estimate F_c, beta, A;
  bool F_c_in_bracket = false;  // the fitted F_c in [F_stuck, F_moving]
  FitQuality q;
};
CriticalForce fit_critical_force(const std::vector<double>& F, const std::vector<double>& V,
                                 const std::vector<double>& se, const CriticalOptions& o = {});

// --- divergence 1/mu_m = C (phi_J - phi)^(-gamma) ---------------------------------------------
// phi_J free (a grid over phi_J > max phi for the start, then nonlinear least squares) or fixed.
struct DivergenceFit {
  bool ok = false;
  bool phi_J_fixed = false;
  Estimate C, gamma, phi_J;       // phi_J: se 0 and a point interval when fixed
  double cov_gamma_phi_J = kNaN;  // covariance of gamma and phi_J (free), scaled as their errors
  FitQuality q;
};
DivergenceFit fit_divergence(const std::vector<double>& phi, const std::vector<double>& inv_mu,
                             const std::vector<double>& se, std::optional<double> phi_J_fixed = {},
                             const FitOptions& o = {});

// --- block averaging (Flyvbjerg-Petersen) --------------------------------------------------------
// Blocks are halved repeatedly; the block size chosen is the smallest B = 2^k with
// B^3 > 2 n (se_k/se_0)^4 (Lee et al. 2011, as pyblock); under 16 points, the naive error.
struct BlockAverage {
  double mean = kNaN, se = kNaN;
  double se_naive = kNaN;
  std::size_t n = 0, block_size = 1;
  std::size_t blocks = 0;  // blocks at the chosen level: intervals use Student t with blocks - 1 dof
  double tau_int = kNaN;   // integrated autocorrelation time in samples: (se/se_naive)^2 / 2
};
BlockAverage block_average(const std::vector<double>& x);

// --- steady state of a series V(t) ---------------------------------------------------------------
// Two rules in turn. (1) MSER (White 1997): the truncation d <= n/2 minimising the marginal
// standard error sum_{i>=d} (V_i - mean_d)^2 / (n - d)^2 (catches short transients sample by
// sample). (2) From there, candidate starts: d itself, then every 1/candidates of the span (in its
// first max_start_frac). At a candidate the rest of the series is tested Geweke-style: mean of its
// first `first_frac` against the mean of its last `last_frac`, both with block-averaged errors,
// z = difference / combined error, rescaled so that z_crit applies although the errors come from
// few blocks (Student t with min(blocks) - 1 dof). t_s is the earliest candidate with |z| < z_crit there and at
// the next passes - 1 candidates (a slow drift moves t_s later or gives found = false). The time average over
// [t_s, end] has a block-averaged error (autocorrelation included), its interval a Student t
// quantile with blocks - 1 dof. Needs 32 samples or more.
struct SteadyOptions {
  std::size_t candidates = 40;
  double max_start_frac = 0.75;
  double first_frac = 0.2, last_frac = 0.5;
  double z_crit = 1.96;
  std::size_t passes = 1;  // successive candidates that must pass
  double level = 0.95;
};
struct SteadyState {
  bool found = false;
  double t_start = kNaN;
  std::size_t i_start = 0;
  double z = kNaN;       // Geweke z at t_start (t-rescaled, compare with z_crit)
  double t_mser = kNaN;  // the MSER truncation (t_start >= t_mser)
  std::size_t i_mser = 0;
  Estimate mean;  // time average over [t_start, end], block-averaged error
  BlockAverage block;
};
SteadyState detect_steady_state(const std::vector<double>& t, const std::vector<double>& V,
                                const SteadyOptions& o = {});

// --- local exponent of d_rms(t) ------------------------------------------------------------------
// Log-spaced windows (windows_per_decade) over t > 0 with d > 0; in each window of at least
// min_points, the least-squares slope of log d on log t, with its standard error. t is the
// geometric centre of the points used.
struct LocalExponent {
  double t = kNaN, exponent = kNaN, se = kNaN;
  std::size_t n = 0;
};
std::vector<LocalExponent> local_exponents(const std::vector<double>& t, const std::vector<double>& d,
                                           double windows_per_decade = 4, std::size_t min_points = 3);
// The late-time exponent (log-log slope over t >= t_from; default: the last decade, or the last
// half of the points if they span less) and its class: "trapped" (< 0.15), "subdiffusive"
// (< 0.35), "diffusive" (<= 0.65), "superdiffusive" (above); "undetermined" without data.
struct Motion {
  Estimate exponent;
  std::string label = "undetermined";
};
std::string classify_exponent(double exponent);
Motion classify_transverse(const std::vector<double>& t, const std::vector<double>& d,
                           std::optional<double> t_from = {}, double level = 0.95);
// The start of that default late window, over sorted positive times.
double late_window_start(const std::vector<double>& t_positive);

// --- the late-time exponent of d_rms with errors from the seeds (bootstrap) ---------------------
// The regression error of classify_transverse treats the points of one seed-averaged curve as
// independent, but a random walk's d_rms(t) at t and t + dt share almost all of their past: that
// error is far too small. Here the seeds, which are independent, are resampled instead.
// r2[s][i] = dy^2 + dz^2 of seed s at t[i]. Each resample draws as many seeds as there are, with
// replacement (mt19937_64 seeded with rng_seed, so the output is deterministic), forms
// d_rms = <r2>^(1/2) over the drawn seeds and fits the log-log slope over one late window (that
// of classify_transverse, chosen once on the full ensemble; t_from overrides it).
// percentile: value = median of the resampled exponents, se = their standard deviation, [lo, hi]
// the (1-level)/2 and (1+level)/2 percentiles. With n seeds it is known to undercover: its width
// is that of a normal interval on a variance biased low by (n-1)/n (about 89% at 95% for n = 8).
// expanded: the expanded percentile interval (Hesterberg 2015, "What teachers should know about
// the bootstrap", sec. 5.2): the tail levels moved to Phi(-sqrt(n/(n-1)) t_{n-1,(1+level)/2}), so
// that for a mean it matches the Student t interval. It needs enough resamples in the tails
// (8 seeds at 95%: 0.6% each side, the default 4000 resamples put ~23 there).
struct BootstrapOptions {
  std::size_t resamples = 4000;
  unsigned long long rng_seed = 20261212;
  double level = 0.95;
};
struct BootstrapExponent {
  bool ok = false;                                   // 2 or more seeds and 3 or more late points
  std::size_t seeds = 0, resamples = 0, points = 0;  // points: late times in the fit
  double t_from = kNaN;
  double full = kNaN;  // the exponent of the full ensemble's d_rms (= classify_transverse's)
  Estimate percentile, expanded;
  std::string label = "undetermined";  // classify_exponent of the median
};
BootstrapExponent bootstrap_late_exponent(const std::vector<double>& t,
                                          const std::vector<std::vector<double>>& r2,
                                          std::optional<double> t_from = {}, const BootstrapOptions& o = {});

// --- the grains' velocity distribution ------------------------------------------------------------
// From states (lab-frame grain velocities, one vector per state): in each state the velocities are
// taken in the grains' COM frame and each component scaled by the state's sqrt(<u^2>/3), so every
// state contributes unit-variance components c. a2 = 3<u^4>/(5<u^2>^2) - 1 per state (docs/model.md);
// the estimate is the mean over states with the standard error between them (Student t interval;
// one state: se from the Gaussian sampling error sqrt(8/(3N)) of a2 at N grains). ks_D is the
// Kolmogorov-Smirnov distance of the pooled c from N(0,1), ks_p its asymptotic p-value (the
// variance is estimated from the data, so p is conservative). The histogram (bins of `bin_width`
// over [-c_max, c_max]) has Poisson errors.
using Velocities = std::vector<std::array<double, 3>>;
struct VelocityDistribution {
  bool ok = false;
  std::size_t states = 0, samples = 0;  // samples: pooled components
  Estimate a2;
  double ks_D = kNaN, ks_p = kNaN;
  std::vector<double> c, density, density_se;  // bin centres, normalised histogram, its errors
};
VelocityDistribution velocity_distribution(const std::vector<Velocities>& states, double bin_width = 0.25,
                                           double c_max = 5.0, double level = 0.95);
// Grain velocities of an extended-XYZ state file (its last frame; FILE@K for frame K); InputError
// naming the file.
Velocities read_grain_velocities(const std::string& path);
// Asymptotic Kolmogorov survival function Q(lambda) with Stephens' small-n correction.
double kolmogorov_p(double D, std::size_t n);

// --- run directories and the `analyze` command ---------------------------------------------------
// Box edges Lx, Ly, Lz (x along the force). The box is part of what a run measures, not only of
// how: in a box too short for a fast intruder it runs into its own periodic wake, so runs in
// different boxes never share a fit.
using Box = std::array<double, 3>;
inline constexpr Box kNoBox{kNaN, kNaN, kNaN};
// "30 x 15 x 15" for tables and titles; "L30x15x15" for file names.
std::string box_text(const Box& b);
std::string box_tag(const Box& b);

struct RunData {
  std::string dir;
  double force = kNaN, phi = kNaN, k = kNaN, V_s = kNaN, V_s_se = kNaN;
  Box box = kNoBox;                             // scene.toml [box] lengths (or summary.json "box")
  double T_s = kNaN, T_s_se = kNaN, a2 = kNaN;  // summary.json (steady window)
  double xi = kNaN, mu = kNaN, dt = kNaN;       // scene.toml, when present
  double grains = kNaN;                         // summary.json "grains" (N), when present
  double steady_from = kNaN, steady_to = kNaN;
  std::size_t seeds = 0;
  std::vector<double> t, V, V_se, d, d_se;  // ensemble.csv
  // dy^2 + dz^2 per seed (seed_NNN.csv, in seed order) at the rows of t; empty without seed files.
  std::vector<std::vector<double>> seed_r2;
  std::vector<std::vector<double>> seed_dy, seed_dz;  // the same rows' dy, dz per seed
  // seeds.csv: each seed's id and steady-state V_s, in file order; empty without seeds.csv.
  std::vector<std::uint64_t> seed_ids;
  std::vector<double> seed_V;
  std::vector<std::string> final_states, fields;  // seed_NNN_final.xyz, seed_NNN_field.csv (sorted)
  std::string cloud;  // ensemble_cloud.csv when the run sampled the cloud, else empty
};
// Reads DIR/summary.json and DIR/ensemble.csv (and the seed_NNN.csv present, whose times must be
// those of ensemble.csv); InputError naming the file on anything missing or inconsistent. The box
// comes from DIR/scene.toml, else from summary.json's "box"; a run with neither is an error.
RunData read_run(const std::string& dir);
// Runs of one point (phi, k, xi, mu, box, dt, F) given more than once. Runs of one protocol (the
// same steady window and series times), e.g. a sweep and the sweep that adds seeds to it, are
// pooled into one run of all their seeds: V_s, T_s, the series and their errors as one ensemble
// of them would give; its dir is "A + B", and its cloud table is dropped (the co-moving fields
// are not pooled). Runs of another window stay points of their own: independent estimates of the
// same V_s. InputError naming both directories when two runs share a seed: they are not
// independent samples, and a fit would count the same trajectories twice.
std::vector<RunData> pooled_runs(std::vector<RunData> runs);
// Whether the velocities of a field file (seed_NNN_field.csv) are in the grains' centre-of-mass
// frame. Files of this version start with their header and are (run.json lists their lab COM
// velocity); files of earlier versions start with one '#' line, which names the COM frame when
// they are in it (otherwise they hold lab-frame velocities).
bool field_in_com_frame(const std::string& field_file);
// Run directories from arguments that are run directories (summary.json) or sweep directories
// (one run directory per point, taken in name order); InputError when an argument is neither.
std::vector<std::string> expand_run_dirs(const std::vector<std::string>& args);

// --- groups of runs, the fits the analysis and the figures share ---------------------------------
// V_s(F) at one (phi, k, xi, box, dt), intruder present (k > 0), runs sorted by force: the
// crossover fits need 3 or more forces with a standard error (ok = false otherwise), the mobility
// 2 or more. A run of one seed has no standard error: it stays in `runs` (drawn and tabulated
// without an error bar) and is left out of the weighted fits (`unweighted`). Runs at different
// time steps are different groups (a time-step check compares them, it does not pool them).
struct ForceGroup {
  double phi = kNaN, k = kNaN, xi = kNaN, dt = kNaN;
  Box box = kNoBox;
  std::vector<const RunData*> runs;
  std::vector<const RunData*> unweighted;  // runs without a standard error, not in the fits
  CrossoverFit free, fixed;                // exponents free; fixed at 1 and 1/2
  MobilityFit mobility;
  CriticalForce critical;  // 2 or more forces
  // How the intervals of free, fixed and mobility were made: "fit covariance" (t quantile of the
  // Welch-Satterthwaite seed dof), or "seed bootstrap" / "seed jackknife" (resample_group_fits).
  std::string interval_method = "fit covariance";
};
std::vector<ForceGroup> force_groups(const std::vector<RunData>& runs);
// T_s(xi) at one (phi, k, F, box, dt) with 3 or more distinct xi that have a standard error
// (runs of one seed left out), runs sorted by xi: T_s = A xi^beta
// with the seeds' errors taken as true (fit) and with the scatter about the line setting the scale
// (fit_scaled: robust to a model that is not exactly a power law).
struct TemperatureGroup {
  double phi = kNaN, k = kNaN, force = kNaN;
  Box box = kNoBox;
  std::vector<const RunData*> runs;
  PowerLawFit fit, fit_scaled;
};
std::vector<TemperatureGroup> temperature_groups(const std::vector<RunData>& runs);
// 1/mu_m(phi) per (k, box) from the force groups that have a mobility and are not in creep (a threshold
// leaves fit_mobility a "linear regime" of stuck points whose mu is noise about zero; its
// inverse would swamp the fit) (3 or more phi): the divergence
// fit with phi_J fixed (when above every phi) and free (4 or more phi).
struct DivergenceSet {
  double k = kNaN;
  Box box = kNoBox;
  std::vector<double> phi, inv_mu, inv_mu_se;
  std::vector<double> inv_mu_dof;  // the dof of each mobility's interval (infinite: known errors)
  DivergenceFit free, fixed;
};
std::vector<DivergenceSet> divergence_sets(const std::vector<ForceGroup>& groups, double phi_J);

// V_s(F) against the box length: force groups that differ only in Lx (same phi, k, xi, Ly, Lz),
// two or more lengths. Per length (ascending) its group's points, and the local exponent
// s = d ln V_s / d ln F between each pair of consecutive forces of that group,
//   s = ln(V2/V1) / ln(F2/F1),  se(s) = [(se1/V1)^2 + (se2/V2)^2]^(1/2) / ln(F2/F1)
// (first order, the two V_s independent; NaN unless both V_s > 0), its interval the t quantile
// of the Welch-Satterthwaite dof of the two parts (seeds - 1 each, at most the larger seeds - 1;
// normal without seed counts). `forces` lists the forces
// present in two or more lengths. Families sorted by (phi, k, xi, Ly, Lz).
struct LocalSlope {
  double F_lo = kNaN, F_hi = kNaN;
  Estimate slope;  // t interval at `level` (its dof in slope.dof)
};
struct BoxLength {
  double Lx = kNaN;
  const ForceGroup* group = nullptr;
  std::vector<LocalSlope> slopes;
};
struct BoxFamily {
  double phi = kNaN, k = kNaN, xi = kNaN, Ly = kNaN, Lz = kNaN;
  std::vector<BoxLength> lengths;
  std::vector<double> forces;
};
LocalSlope local_slope(double F1, double V1, double se1, double F2, double V2, double se2,
                       double level = 0.95, std::size_t seeds1 = 0, std::size_t seeds2 = 0);
std::vector<BoxFamily> box_families(const std::vector<ForceGroup>& groups, double level = 0.95);

struct AnalyzeOptions {
  std::string out = "analysis.json";
  double phi_J = 0.48;  // the fixed phi_J of the divergence fit (docs/model.md)
};
// Arguments: run or sweep directories (expand_run_dirs).
// Per run: steady-state start, time-averaged V, transverse-motion class and the local exponents
// of d_rms (JSON: [t, exponent, se] per log window, 4 per decade), the velocity distribution of
// the final states (a2, KS distance). Per force group (above): the crossover fits and the mobility.
// Per temperature group: the T_s(xi) exponent (the paper: 4/3). Per k with 2 or more such groups: V_cross (exponents fixed) as a
// weighted mean with a constancy test, F_cross against phi as a weighted line (the paper: V_cross
// independent of phi, F_cross linear in phi). With 3 or more groups of one k having a mobility:
// the divergence fit (phi_J free and fixed). Markdown to `md`, JSON to o.out. Returns the JSON text.
std::string analyze(const std::vector<std::string>& dirs, const AnalyzeOptions& o = {},
                    std::FILE* md = stdout);

}  // namespace imd::analysis
