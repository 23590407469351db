#pragma once
// Statistics over seeds: Student t intervals for the number of seeds, fits across forces with
// errors from resampling whole seeds, model-free crossovers, the joint (phi_J, gamma) region of
// the divergence fit, and the multi-time-origin mean-square displacement.
//
// Why whole seeds. The points of a sweep share their seeds: seed s at force F1 and at force F2
// starts from the same prepared packing and draws the same noise stream, so V_s(F1) and V_s(F2)
// are correlated and a weighted fit that treats the forces as independent gets its errors wrong.
// Resampling whole seeds (every force of a seed together) keeps that correlation. The estimator
// is the fit of the per-force seed means weighted by their standard errors, both recomputed from
// the seeds drawn.
//
// Intervals. With n seeds: value +- t_{n-1} se, t the Student quantile (4 seeds at 95%: 3.18,
// not 1.96). The bootstrap (n >= min_bootstrap) takes se as the standard deviation of the
// resampled estimates times sqrt(n / (n - 1)), which removes the bootstrap's (n - 1)/n bias of a
// variance, so that for a mean the interval is the t interval. Below min_bootstrap seeds, the
// seed-blocked jackknife: se^2 = (n - 1)/n sum_i (theta_(i) - theta_(.))^2, exact for a mean.
//
// The quantile of an estimate is that of its own number of seeds. Forces of one group can have
// different numbers of seeds (8 at the small forces, 4 above): a point takes the t quantile of its
// own seeds, an estimate over several forces that of its effective number (effective_dof), never
// the group's largest.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/io/json_file.hpp"

namespace imd::analysis {

// Two-sided Student t quantile for `seeds` seeds (dof = seeds - 1) at `level`; NaN below 2.
double t_quantile(double level, std::size_t seeds);
// mean +- t_{n-1} se.
Estimate t_interval(double mean, double se, std::size_t seeds, double level = 0.95);
// The same for a (Welch-Satterthwaite, not whole) number of degrees of freedom dof > 0; infinite
// dof: the normal quantile.
double t_quantile_dof(double level, double dof);
Estimate t_interval_dof(double mean, double se, double dof, double level = 0.95);
// Welch-Satterthwaite: the degrees of freedom of sum_i v_i, where the variance part v_i has dof_i
// degrees of freedom: (sum v_i)^2 / sum (v_i^2 / dof_i). NaN when no v_i is positive; infinite
// when every dof_i is.
double satterthwaite_dof(const std::vector<double>& v, const std::vector<double>& dof);
// A fit is rejected when its chi2 p-value is below this.
inline constexpr double kRejectP = 0.01;
inline bool rejected(const FitQuality& q) { return q.dof > 0 && q.p_value < kRejectP; }

// --- resampling whole seeds ------------------------------------------------------------------
// values[b][j]: seed b's value in column j (a run, a lag ...), NaN where seed b is absent.
// A column's mean is over the seeds present in it.
struct SeedBlocks {
  std::vector<std::uint64_t> ids;           // seed ids, one per block
  std::vector<std::vector<double>> values;  // [block][column]
  std::size_t columns = 0;
};
// The seeds of runs (RunData::seed_ids / seed_V), one block per distinct seed id, one column per
// run in the order given.
SeedBlocks seed_blocks(const std::vector<const RunData*>& runs);
// Column means over the blocks in `pick` (repeats allowed); NaN where no picked seed is present.
std::vector<double> column_means(const SeedBlocks& b, const std::vector<std::size_t>& pick);
// Column standard errors over the blocks in `pick` (sd / sqrt(n), repeats counted); NaN below 2.
std::vector<double> column_se(const SeedBlocks& b, const std::vector<std::size_t>& pick);
std::vector<double> column_se(const SeedBlocks& b);  // over all blocks

// An estimator sees the column means of a set of seeds and their standard errors, so that a
// weighted fit re-weights with every resample (weights from 4 seeds are noisy: holding them
// fixed would leave their noise out of the error).
struct SeedSample {
  std::vector<double> mean, se;
};
using SeedEstimator = std::function<std::vector<double>(const SeedSample& s)>;
struct ResampleOptions {
  std::size_t resamples = 2000;
  std::size_t min_bootstrap = 8;  // fewer seeds: jackknife
  std::uint64_t rng_seed = 20261218;
  double level = 0.95;
};
struct Resampled {
  bool ok = false;
  std::string method;     // "bootstrap" or "jackknife"
  std::size_t seeds = 0;  // blocks
  std::size_t used = 0;   // resamples (bootstrap) or leave-one-out fits (jackknife) that gave finite values
  std::vector<Estimate> params;  // value from all seeds, se from the resampling, t interval
  std::vector<double> dof;       // per parameter: the degrees of freedom of its t quantile
};
// The degrees of freedom of an estimate over columns with different numbers of seeds n_j: its
// variance split by column, v_j = (d theta / d mean_j)^2 se_j^2 (central differences of the
// estimator at +-0.1 se_j), combined by Welch-Satterthwaite with n_j - 1 for column j, and capped at
// n - 1 for the n seeds present in any of those columns, since the columns share their seeds.
// Columns the estimate does not depend on do not count. An estimate over columns of n_j seeds each has n_j - 1; the top slope of
// a group with 8 seeds at small F and 4 at the two largest forces has 3, not 7.
std::vector<double> effective_dof(const SeedBlocks& b, const SeedEstimator& estimate,
                                  const SeedSample& all_seeds, const std::vector<double>& full);
// Applies `estimate` to all seeds and to the resamples. A bootstrap resample whose estimate is
// not finite is dropped (counted out of `used`); a jackknife needs every leave-one-out finite.
Resampled resample_seeds(const SeedBlocks& b, const SeedEstimator& estimate, const ResampleOptions& o = {});
// The intervals of a force group's fits from resampling its seeds, where every weighted run has
// per-seed values (seeds.csv): the free crossover (a1, a2, F_cross, V_cross), the fixed one
// (F_cross, V_cross, mu = Vc/Fc) and the mobility (mu and the log-log slope over the linear set
// chosen on all seeds), each refitted with its weights on every resample; values stay those of
// the fit, positive scales are resampled on their logarithm. A parameter the resampling cannot
// give (a jackknife fit that fails) keeps its fit interval. Returns whether it resampled.
bool resample_group_fits(ForceGroup& g, const ResampleOptions& o = {});
// exp of an estimate of a logarithm (positive parameters are resampled on their logarithm).
Estimate exp_estimate(const Estimate& log_e);

// --- crossover of V_s(F), several definitions --------------------------------------------------
// Fixed before looking at the data:
//   "asymptotes": the small-F Stokes line V = mu F (through the origin, over the n_small smallest
//                forces) meets the large-F line V = b F^(1/2) (b a weighted mean of V/F^(1/2) over
//                the n_large largest forces): F_x = (b/mu)^2, V_x = b^2/mu;
//   "slope 3/4":  where the local slope d ln V / d ln F between consecutive forces (placed at
//                their geometric mean) first falls through 3/4, halfway between 1 and 1/2, by
//                linear interpolation in ln F; V_x interpolated on the log-log polyline;
//   "fit s = 1, 2, 4": the two-power-law crossover form with exponents fixed at 1 and 1/2 and
//                sharpness s (fit_crossover).
// Each returns {ln F_x, ln V_x}, NaN where undefined.
std::vector<double> asymptote_crossover(const std::vector<double>& F, const std::vector<double>& V,
                                        const std::vector<double>& se, std::size_t n_small,
                                        std::size_t n_large = 2);
std::vector<double> slope_crossover(const std::vector<double>& F, const std::vector<double>& V,
                                    double slope = 0.75);

struct CrossoverDefinition {
  std::string name;
  Estimate F_cross, V_cross;          // seed-resampled, t intervals
  double F_dof = kNaN, V_dof = kNaN;  // degrees of freedom of their t quantiles
  FitQuality q;                       // fits only (dof 0 otherwise)
  bool is_rejected = false;           // a fit with p < kRejectP: its F, V carry errors scaled by chi2/dof
};
// Per force group: V_s at each force with its t interval, the crossover by every definition, the
// spread between definitions, and the local slope between the two largest forces, with errors
// from resampling the seeds the forces share.
struct SeedGroupStats {
  const ForceGroup* group = nullptr;
  std::size_t seeds = 0;      // distinct seed ids over the group
  bool shared_seeds = false;  // every seed present at every force
  std::string method;
  std::vector<Estimate> V;  // per run: V_s with its t interval (the run's own seeds)
  std::vector<std::size_t> V_seeds;
  std::vector<CrossoverDefinition> crossovers;
  // Over the definitions that stand (rejected fits left out): the systematic error of the crossover.
  double V_cross_lo = kNaN, V_cross_hi = kNaN, F_cross_lo = kNaN, F_cross_hi = kNaN;
  Estimate top_slope;  // d ln V / d ln F between the two largest forces
  double top_slope_dof = kNaN;
  double top_F_lo = kNaN, top_F_hi = kNaN;
};
SeedGroupStats seed_group_stats(const ForceGroup& g, const ResampleOptions& o = {});

// The ratio V_cross(phi_b) / V_cross(phi_a) of two independent groups, per definition that stands
// at both (not a rejected fit): the two log errors added in quadrature, the t quantile of their
// Welch-Satterthwaite degrees of freedom.
struct CrossoverRatio {
  std::string name;
  Estimate ratio;
  double dof = kNaN;
};
std::vector<CrossoverRatio> crossover_ratios(const SeedGroupStats& a, const SeedGroupStats& b,
                                             double level = 0.95);

// --- the crossover against phi, per definition ----------------------------------------------
// The paper: V_cross independent of phi, F_cross linear in phi. Per (k, xi, box, dt) and per
// crossover definition, over the phi where that definition stands: the weighted mean of ln V_cross
// with its chi2 test of constancy, and the weighted line F_cross = a + b phi with its chi2 test.
// A fit rejected at a phi (p < kRejectP), or a definition without an error there, is left out at
// that phi and named: a rejected fit never feeds a test. The errors are the seed-resampled ones
// (fits that stand: their own covariance when no per-seed values exist); the intervals take the
// t quantile of their Welch-Satterthwaite degrees of freedom; the p-values take the errors as
// normal (with few seeds they are somewhat too small). The spread of the tested definitions'
// V_cross means is the systematic error of the definition.
struct CrossoverAcrossPhi {
  double k = kNaN, xi = kNaN, dt = kNaN;
  Box box = kNoBox;
  std::vector<const SeedGroupStats*> groups;  // in phi order, those with crossovers
  struct Definition {
    std::string name;
    std::vector<double> phi;            // where it enters the tests
    std::vector<std::string> left_out;  // "0.2 (rejected)", "0.4 (no error)"
    Estimate V_mean;                    // exp of the weighted mean of ln V_cross, t interval
    double V_dof = kNaN;
    FitQuality V_constant;  // chi2 of ln V_cross about its mean (dof: phis - 1)
    Estimate F_slope;       // dF_cross / dphi, t interval
    double F_dof = kNaN;
    FitQuality F_line;  // chi2 of the line (dof: phis - 2)
  };
  std::vector<Definition> definitions;
  double V_sys_lo = kNaN, V_sys_hi = kNaN;  // range of V_mean over definitions tested on 2+ phi
};
std::vector<CrossoverAcrossPhi> crossovers_across_phi(const std::vector<SeedGroupStats>& groups,
                                                      double level = 0.95);

// --- the divergence fit's joint (phi_J, gamma) region ---------------------------------------------
// The covariance ellipse of (phi_J, gamma) at `level` joint coverage: delta chi2 = chi2_2 quantile
// (5.99 at 95%) with known errors, 2 F_{2,nu} (the F quantile) when the fit's intervals carry nu
// seed dof (the smaller of phi_J's and gamma's), half-axes sqrt(delta chi2 * eigenvalue), the projections of the region onto each
// axis, and the correlation coefficient. By fitted phi range: the free fit over every contiguous
// range of 4 or more of the sorted phi.
struct JointRegion {
  bool ok = false;
  double phi_J = kNaN, gamma = kNaN;
  double var_phi_J = kNaN, var_gamma = kNaN, cov = kNaN, corr = kNaN;
  double delta_chi2 = kNaN;
  double dof = kNaN;  // of the region's quantile (infinite: chi2_2)
  double axis_major = kNaN, axis_minor = kNaN,
         angle = kNaN;  // angle of the major axis to the phi_J axis (rad)
  double phi_J_lo = kNaN, phi_J_hi = kNaN, gamma_lo = kNaN, gamma_hi = kNaN;  // projections
};
JointRegion joint_region(const DivergenceFit& f, double level = 0.95);
struct RangeFit {
  double phi_lo = kNaN, phi_hi = kNaN;
  std::size_t points = 0;
  DivergenceFit fit;
  JointRegion region;
};
std::vector<RangeFit> divergence_by_range(const DivergenceSet& d, std::size_t min_points = 4,
                                          double level = 0.95);

// --- multi-time-origin mean-square displacement over a window ---------------------------------
// Per seed, msd(tau) = < (y(t0 + tau) - y(t0))^2 + (z(t0 + tau) - z(t0))^2 > over every origin t0
// with t0 and t0 + tau in [t_from, t_to]; lags on a log grid (lags_per_decade) from one sample to
// half the window, so that every lag has many origins. d_rms = msd^(1/2) over the seed mean, the
// local exponent of d_rms between consecutive lags, and the late exponent (the slope of
// ln d_rms on ln tau over the last decade of lags, or the last half if they span less) with
// errors from resampling the seeds. caged: d_rms at the largest lag below one grain diameter
// (an exponent of a sub-diameter displacement measures the cage, not diffusion).
struct MsdPoint {
  double tau = kNaN;
  Estimate d_rms;                // t interval over seeds
  double local_exponent = kNaN;  // from the previous lag to this one
};
struct WindowMsd {
  bool ok = false;
  double t_from = kNaN, t_to = kNaN;
  std::size_t seeds = 0;
  std::vector<MsdPoint> points;
  Estimate late_exponent;   // seed-resampled, t interval
  double late_from = kNaN;  // smallest lag in the late fit
  bool caged = false;
  std::string method;
};
WindowMsd window_msd(const std::vector<double>& t, const std::vector<std::vector<double>>& dy,
                     const std::vector<std::vector<double>>& dz, double t_from, double t_to,
                     double lags_per_decade = 8, const ResampleOptions& o = {});

// --- everything above for one analysis, and its writers ----------------------------------------
struct SeedAnalysis {
  std::vector<SeedGroupStats> groups;
  struct Ratio {
    const SeedGroupStats *a = nullptr, *b = nullptr;
    std::vector<CrossoverRatio> ratios;
    double lo = kNaN, hi = kNaN;  // spread of the central ratios over definitions
  };
  std::vector<Ratio> ratios;
  std::vector<CrossoverAcrossPhi> across_phi;
  struct Divergence {
    const DivergenceSet* set = nullptr;
    JointRegion free_region;
    std::vector<RangeFit> ranges;
  };
  std::vector<Divergence> divergence;
  struct Displacement {
    const RunData* run = nullptr;
    double t_end = kNaN;
    Estimate d_end;  // ensemble d_rms at the last row (since t = 0), t interval
    BootstrapExponent exponent;
    WindowMsd window;  // with per-seed series only
  };
  std::vector<Displacement> displacements;
};
SeedAnalysis seed_analysis(const std::vector<RunData>& runs, const std::vector<ForceGroup>& groups,
                           const std::vector<DivergenceSet>& divergence, const ResampleOptions& o = {});
void write_seed_markdown(const SeedAnalysis& a, std::FILE* md);
Json seed_json(const SeedAnalysis& a);  // one JSON object
Json across_phi_json(const CrossoverAcrossPhi& c);

}  // namespace imd::analysis
