// The `analyze` command: run directories (summary.json, ensemble.csv) -> fits, a Markdown
// report on stdout and analysis.json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "intrudermd/analysis.hpp"
#include "intrudermd/errors.hpp"

namespace imd::analysis {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError(p.string() + ": cannot read (not a run directory?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A number (or null -> NaN) or an array of numbers for "key" in a flat JSON object.
std::vector<double> json_numbers(const std::string& text, const std::string& key, const std::string& file,
                                 bool required) {
  const std::string k = "\"" + key + "\"";
  const std::size_t p = text.find(k);
  if (p == std::string::npos) {
    if (required) throw InputError(file + ": no key \"" + key + "\"");
    return {};
  }
  std::size_t i = text.find(':', p + k.size());
  if (i == std::string::npos) throw InputError(file + ": key \"" + key + "\" has no value");
  ++i;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  std::vector<double> out;
  auto one = [&](std::size_t& j) {
    while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (text.compare(j, 4, "null") == 0) {
      j += 4;
      out.push_back(kNaN);
      return;
    }
    char* end = nullptr;
    const double v = std::strtod(text.c_str() + j, &end);
    if (end == text.c_str() + j) throw InputError(file + ": key \"" + key + "\" is not a number");
    out.push_back(v);
    j = static_cast<std::size_t>(end - text.c_str());
  };
  if (i < text.size() && text[i] == '[') {
    ++i;
    while (true) {
      one(i);
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i < text.size() && text[i] == ',') ++i;
      else break;
    }
  } else {
    one(i);
  }
  return out;
}

std::string fmt(double v, int digits = 6) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string json_est(const Estimate& e) {
  return "{\"value\": " + fmt(e.value, 9) + ", \"se\": " + fmt(e.se) + ", \"ci\": [" + fmt(e.lo) + ", " +
         fmt(e.hi) + "]}";
}

std::string md_est(const Estimate& e) {
  if (!std::isfinite(e.value)) return "-";
  char b[160];
  if (e.se == 0.0) std::snprintf(b, sizeof b, "%.4g (fixed)", e.value);
  else std::snprintf(b, sizeof b, "%.4g +- %.2g [%.4g, %.4g]", e.value, e.se, e.lo, e.hi);
  return b;
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

}  // namespace

RunData read_run(const std::string& dir) {
  RunData r;
  r.dir = dir;
  const fs::path sp = fs::path(dir) / "summary.json";
  const std::string s = slurp(sp);
  const std::string sf = sp.string();
  r.force = json_numbers(s, "force", sf, true).at(0);
  r.phi = json_numbers(s, "phi", sf, true).at(0);
  r.V_s = json_numbers(s, "V_s", sf, true).at(0);
  r.V_s_se = json_numbers(s, "V_s_se", sf, true).at(0);
  const auto k = json_numbers(s, "intruder_k", sf, false);
  r.k = k.empty() ? kNaN : k[0];
  const auto seeds = json_numbers(s, "seeds", sf, false);
  r.seeds = seeds.empty() || !std::isfinite(seeds[0]) ? 0 : static_cast<std::size_t>(seeds[0]);
  const auto w = json_numbers(s, "steady_window", sf, false);
  if (w.size() == 2) r.steady_from = w[0], r.steady_to = w[1];

  const fs::path ep = fs::path(dir) / "ensemble.csv";
  std::istringstream in(slurp(ep));
  std::string line;
  std::vector<std::string> cols;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) f.push_back(c);
    if (cols.empty()) {
      cols = f;
      continue;
    }
    if (f.size() != cols.size())
      throw InputError(ep.string() + ":" + std::to_string(lineno) + ": " + std::to_string(f.size()) +
                       " fields, header has " + std::to_string(cols.size()));
    auto get = [&](const char* name, std::vector<double>& dst) {
      const auto it = std::find(cols.begin(), cols.end(), name);
      if (it == cols.end()) throw InputError(ep.string() + ": no column " + name);
      dst.push_back(std::strtod(f[static_cast<std::size_t>(it - cols.begin())].c_str(), nullptr));
    };
    get("t", r.t);
    get("V_mean", r.V);
    get("V_se", r.V_se);
    get("d_rms", r.d);
    get("d_rms_se", r.d_se);
  }
  if (cols.empty()) throw InputError(ep.string() + ": no header");
  return r;
}

std::string analyze(const std::vector<std::string>& dirs, const AnalyzeOptions& o, std::FILE* md) {
  if (dirs.empty()) throw InputError("analyze: no run directories given");
  std::vector<RunData> runs;
  for (const auto& d : dirs) runs.push_back(read_run(d));

  std::string js = "{\n  \"runs\": [\n";
  std::fprintf(md, "## Runs\n\n| run | phi | k | F | V_s (summary) | t_s (detected) | <V> over [t_s, end] | tau_int | d_rms exponent (late) | transverse |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunData& r = runs[i];
    const SteadyState ss = detect_steady_state(r.t, r.V);
    const Motion mo = classify_transverse(r.t, r.d);
    std::string le = "[";
    for (const auto& e : local_exponents(r.t, r.d))
      le += std::string(le.size() > 1 ? ", " : "") + "[" + fmt(e.t) + ", " + fmt(e.exponent) + ", " + fmt(e.se) + "]";
    le += "]";
    std::fprintf(md, "| %s | %.4g | %.3g | %.6g | %.5g +- %.2g | %s | %s | %s | %s | %s |\n", r.dir.c_str(), r.phi,
                 r.k, r.force, r.V_s, r.V_s_se, ss.found ? fmt(ss.t_start, 5).c_str() : "not found",
                 ss.found ? md_est(ss.mean).c_str() : "-", ss.found ? fmt(ss.block.tau_int, 3).c_str() : "-",
                 md_est(mo.exponent).c_str(), mo.label.c_str());
    js += "    {\"dir\": " + json_string(r.dir) + ", \"phi\": " + fmt(r.phi) + ", \"k\": " + fmt(r.k) +
          ", \"force\": " + fmt(r.force, 9) + ", \"V_s\": " + fmt(r.V_s, 9) + ", \"V_s_se\": " + fmt(r.V_s_se) +
          ", \"steady_found\": " + (ss.found ? "true" : "false") + ", \"t_steady\": " + fmt(ss.t_start) + ", \"t_mser\": " + fmt(ss.t_mser) +
          ", \"V_time_average\": " + json_est(ss.mean) + ", \"block_size\": " + fmt(double(ss.block.block_size)) +
          ", \"tau_int_samples\": " + fmt(ss.block.tau_int) + ", \"d_rms_exponent\": " + json_est(mo.exponent) +
          ", \"transverse\": " + json_string(mo.label) +
          ", \"d_rms_local_exponents\": " + le + "}" + (i + 1 < runs.size() ? "," : "") + "\n";
  }
  js += "  ],\n  \"groups\": [\n";

  // Groups of runs at one (phi, k).
  std::map<std::pair<long, long>, std::vector<const RunData*>> groups;
  for (const auto& r : runs)
    groups[{std::lround(r.phi * 1e4), std::isfinite(r.k) ? std::lround(r.k * 1e3) : -1}].push_back(&r);
  struct Mob {
    double phi, k, inv, inv_se;
  };
  std::vector<Mob> mobs;
  struct Cross {
    double phi, k;
    Estimate F, V;
  };
  std::vector<Cross> crosses;
  bool first_group = true;
  bool header = false;
  for (auto& [key, g] : groups) {
    if (g.size() < 3) continue;
    std::sort(g.begin(), g.end(), [](auto* a, auto* b) { return a->force < b->force; });
    std::vector<double> F, V, S;
    for (auto* r : g) F.push_back(r->force), V.push_back(r->V_s), S.push_back(r->V_s_se);
    const CrossoverFit free = fit_crossover(F, V, S);
    CrossoverOptions fx;
    fx.fix_exponents = true;
    const CrossoverFit fixed = fit_crossover(F, V, S, fx);
    const MobilityFit mob = fit_mobility(F, V, S);
    const double phi = g.front()->phi, k = g.front()->k;
    if (!header) {
      std::fprintf(md, "\n## V_s(F) per (phi, k)  (crossover V = Vc[(F/Fc)^(-2a1) + (F/Fc)^(-2a2)]^(-1/2); 95%% CI)\n\n"
                       "| phi | k | forces | a1 (small F) | a2 (large F) | F_cross | V_cross | chi2/dof | F_cross (a1=1, a2=1/2) | V_cross (a1=1, a2=1/2) | mu_m (linear regime) | linear points | mu_m = Vc/Fc (a1=1, a2=1/2) |\n"
                       "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
      header = true;
    }
    std::fprintf(md, "| %.4g | %.3g | %zu | %s | %s | %s%s | %s | %s/%d | %s | %s | %s | %s | %s |\n", phi, k, g.size(),
                 md_est(free.small_exponent).c_str(), md_est(free.large_exponent).c_str(),
                 md_est(free.F_cross).c_str(), free.ok && !free.cross_in_range ? " (outside the data)" : "",
                 md_est(free.V_cross).c_str(), fmt(free.q.chi2, 3).c_str(), free.q.dof,
                 md_est(fixed.F_cross).c_str(), md_est(fixed.V_cross).c_str(),
                 mob.found ? md_est(mob.mu).c_str() : "no linear regime",
                 mob.found ? (std::to_string(mob.n_linear) + " (F <= " + fmt(mob.F_max_linear, 4) + ")").c_str() : "0",
                 md_est(fixed.small_prefactor).c_str());
    auto jcross = [&](const CrossoverFit& c) {
      return "{\"ok\": " + std::string(c.ok ? "true" : "false") + ", \"small_exponent\": " + json_est(c.small_exponent) +
             ", \"large_exponent\": " + json_est(c.large_exponent) + ", \"F_cross\": " + json_est(c.F_cross) +
             ", \"V_cross\": " + json_est(c.V_cross) + ", \"small_prefactor\": " + json_est(c.small_prefactor) +
             ", \"large_prefactor\": " + json_est(c.large_prefactor) + ", \"sharpness\": " + fmt(c.sharpness) +
             ", \"cross_in_range\": " + (c.cross_in_range ? "true" : "false") + ", \"chi2\": " + fmt(c.q.chi2) +
             ", \"dof\": " + std::to_string(c.q.dof) + ", \"p_value\": " + fmt(c.q.p_value) + "}";
    };
    js += std::string(first_group ? "" : ",\n") + "    {\"phi\": " + fmt(phi) + ", \"k\": " + fmt(k) +
          ", \"forces\": " + std::to_string(g.size()) + ",\n     \"crossover_free\": " + jcross(free) +
          ",\n     \"crossover_fixed_exponents\": " + jcross(fixed) + ",\n     \"mobility\": {\"found\": " +
          (mob.found ? "true" : "false") + ", \"mu\": " + json_est(mob.mu) + ", \"n_linear\": " +
          std::to_string(mob.n_linear) + ", \"F_max_linear\": " + fmt(mob.F_max_linear) + ", \"slope\": " +
          json_est(mob.slope) + "}}";
    first_group = false;
    if (fixed.ok) crosses.push_back({phi, k, fixed.F_cross, fixed.V_cross});
    if (mob.found && mob.mu.value > 0.0)
      mobs.push_back({phi, k, 1.0 / mob.mu.value, mob.mu.se / (mob.mu.value * mob.mu.value)});
  }
  js += "\n  ],\n  \"crossover_vs_phi\": [\n";

  // The paper: V_cross independent of phi, F_cross linear in phi (exponents fixed at 1 and 1/2).
  std::map<long, std::vector<Cross>> cbyk;
  for (const auto& c : crosses) cbyk[std::isfinite(c.k) ? std::lround(c.k * 1e3) : -1].push_back(c);
  bool first_c = true, cheader = false;
  for (auto& [kk, cs] : cbyk) {
    if (cs.size() < 2) continue;
    std::vector<double> p, V, Vs, F, Fs;
    for (const auto& c : cs)
      p.push_back(c.phi), V.push_back(c.V.value), Vs.push_back(c.V.se), F.push_back(c.F.value), Fs.push_back(c.F.se);
    const MeanFit vm = weighted_mean(V, Vs);
    const LineFit fl = fit_line(p, F, Fs);
    if (!cheader) {
      std::fprintf(md, "\n## Crossover against phi (exponents fixed at 1 and 1/2)\n\n| k | phis | V_cross (weighted mean) | p(V_cross constant) | dF_cross/dphi | F_cross at phi = 0 | p(line) |\n|---|---|---|---|---|---|---|\n");
      cheader = true;
    }
    std::fprintf(md, "| %.3g | %zu | %s | %s | %s | %s | %s |\n", cs.front().k, cs.size(), md_est(vm.mean).c_str(),
                 fmt(vm.q.p_value, 3).c_str(), md_est(fl.slope).c_str(), md_est(fl.intercept).c_str(),
                 fmt(fl.q.p_value, 3).c_str());
    js += std::string(first_c ? "" : ",\n") + "    {\"k\": " + fmt(cs.front().k) + ", \"phis\": " +
          std::to_string(cs.size()) + ", \"V_cross_mean\": " + json_est(vm.mean) + ", \"V_cross_chi2\": " +
          fmt(vm.q.chi2) + ", \"V_cross_p_constant\": " + fmt(vm.q.p_value) + ", \"F_cross_slope\": " +
          json_est(fl.slope) + ", \"F_cross_intercept\": " + json_est(fl.intercept) + ", \"F_cross_line_p\": " +
          fmt(fl.q.p_value) + "}";
    first_c = false;
  }
  js += "\n  ],\n  \"divergence\": [\n";

  // The divergence of 1/mu_m with phi, per k.
  std::map<long, std::vector<Mob>> byk;
  for (const auto& m : mobs) byk[std::isfinite(m.k) ? std::lround(m.k * 1e3) : -1].push_back(m);
  bool first_div = true;
  bool dheader = false;
  for (auto& [kk, ms] : byk) {
    if (ms.size() < 3) continue;
    std::vector<double> p, y, s;
    for (const auto& m : ms) p.push_back(m.phi), y.push_back(m.inv), s.push_back(m.inv_se);
    const double pmax = *std::max_element(p.begin(), p.end());
    const DivergenceFit fixed = o.phi_J > pmax ? fit_divergence(p, y, s, o.phi_J) : DivergenceFit{};
    const DivergenceFit free = ms.size() >= 4 ? fit_divergence(p, y, s) : DivergenceFit{};
    if (!dheader) {
      std::fprintf(md, "\n## 1/mu_m = C (phi_J - phi)^(-gamma)\n\n| k | points | phi_J | gamma | C | chi2/dof |\n|---|---|---|---|---|---|\n");
      dheader = true;
    }
    for (const DivergenceFit* d : {&free, &fixed}) {
      if (!d->ok) continue;
      std::fprintf(md, "| %.3g | %zu | %s | %s | %s | %s/%d |\n", ms.front().k, ms.size(), md_est(d->phi_J).c_str(),
                   md_est(d->gamma).c_str(), md_est(d->C).c_str(), fmt(d->q.chi2, 3).c_str(), d->q.dof);
      js += std::string(first_div ? "" : ",\n") + "    {\"k\": " + fmt(ms.front().k) + ", \"points\": " +
            std::to_string(ms.size()) + ", \"phi_J_fixed\": " + (d->phi_J_fixed ? "true" : "false") +
            ", \"phi_J\": " + json_est(d->phi_J) + ", \"gamma\": " + json_est(d->gamma) + ", \"C\": " +
            json_est(d->C) + ", \"chi2\": " + fmt(d->q.chi2) + ", \"dof\": " + std::to_string(d->q.dof) + "}";
      first_div = false;
    }
  }
  js += "\n  ]\n}\n";
  if (!header)
    std::fprintf(md, "\n(no (phi, k) with 3 or more forces: no V_s(F) fit)\n");

  if (!o.out.empty()) {
    std::ofstream f(o.out);
    if (!f) throw InputError(o.out + ": cannot write");
    f << js;
    if (!f) throw InputError(o.out + ": write failed");
  }
  return js;
}

}  // namespace imd::analysis
