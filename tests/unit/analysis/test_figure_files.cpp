// Every figure rendered by gnuplot from a small set of fake run directories, and its files read
// back: the PNG and the SVG exist and are not empty, the SVG parses as XML (Debian's
// /usr/bin/python3, xml.etree) and shows the titles, axis labels and legend entries its script
// names, every series the script plots has rows, each script runs on its own under gnuplot with
// nothing on stderr, and the points a log axis cannot show are counted on the figure. gnuplot or
// python3 missing fails the suite when CI=true and skips these tests otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>

#include "figure_fixture.hpp"
#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/analysis/cloud_table.hpp"
#include "intrudermd/analysis/figures.hpp"
#include "support.hpp"

using namespace imd;
using namespace imd::analysis;
namespace fs = std::filesystem;

namespace {

constexpr const char* kPython = "/usr/bin/python3";

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Per-seed transverse series (t, dy, dz) of random walks on the ensemble's rows, so that Fig. 5
// has its late-time bootstrap bars.
void write_seed_series(const fs::path& d, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 0.2);
  for (int s = 0; s < 6; ++s) {
    char name[32];
    std::snprintf(name, sizeof name, "seed_%03d.csv", s);
    std::ofstream out(d / name);
    out << "t,dy,dz\n";
    double y = 0, z = 0;
    for (int i = 0; i <= 200; ++i) {
      out << 0.5 * i << ',' << y << ',' << z << '\n';
      y += g(rng), z += g(rng);
    }
  }
}

// ensemble_cloud.csv of two seeds of a fake cloud, written by the real table writer: a gas
// thinned ahead of the intruder, so the map and the axial profile have structure.
void write_cloud(const fs::path& d, std::mt19937_64& rng) {
  Scene s = default_scene();
  for (const char* set : {"cloud.interval=0.5", "cloud.behind=8.0", "cloud.ahead=8.0", "cloud.radius=6.0",
                          "cloud.dx=1.0", "cloud.dr=1.0", "cloud.width=0.7"})
    apply_override(s, set);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<CloudSums> seeds;
  for (int k = 0; k < 2; ++k) {
    System sys = test::make_system({20.0, 14.0, 14.0}, 0.0, 5.0);
    sys.intruder.x = {10.0, 7.0, 7.0};
    sys.grains.resize(3000);
    std::size_t n = 0;
    while (n < sys.grains.size()) {
      const double x = 20.0 * u(rng);
      if (x > 10.0 && u(rng) < 0.5 * (x - 10.0) / 10.0) continue;  // fewer ahead
      sys.grains.x[n] = x, sys.grains.y[n] = 14.0 * u(rng), sys.grains.z[n] = 14.0 * u(rng);
      sys.grains.vx[n] = 0.3 + g(rng), sys.grains.vy[n] = g(rng), sys.grains.vz[n] = g(rng);
      ++n;
    }
    CloudSums sums(cloud_grid(s));
    add_cloud_sample(sys, {}, std::vector<std::uint8_t>(n, 0), {}, sums);
    seeds.push_back(std::move(sums));
  }
  std::ofstream(d / "ensemble_cloud.csv") << cloud_ensemble_csv(s, seeds);
}

// The fixture: k = 5 at phi 0.1 ... 0.4 over nine forces (Figs. 2-5; Fig. 1 at phi 0.1 with two
// field files; per-seed series at phi 0.4), k = 3 at phi 0.3 in a 30- and a 60-long box with two
// V_s < 0 in the short one (Fig. 3 per box, the box comparison, the note), and four heated runs
// with final states (T_s(xi), the velocity distribution), and two grain runs with structure tables.
// GCC 12 reports a bogus overlap (-Wrestrict) in std::string's insert when a literal is prepended to
// a temporary string, as in the directory names here: GCC bug 105329.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
fs::path fixture(const std::string& tag) {
  const fs::path root = test::scratch_dir(tag);
  fs::remove_all(root);
  std::mt19937_64 rng(21);
  test::write_pulled_runs(
      root / "pulled", rng, [](double phi, int i) { return phi == 0.1 && (i == 4 || i == 6); },
      [&](const fs::path& d, double phi, int i) {
        if (phi == 0.4) write_seed_series(d, rng);
        if (phi == 0.1 && i == 4) write_cloud(d, rng);
      });
  for (double Lx : {30.0, 60.0})
    for (double F : {1.0, 3.0, 10.0, 30.0, 100.0, 300.0}) {
      const double V = Lx == 30.0 && F < 5.0 ? -0.01 * F : 0.1 * F / std::sqrt(1.0 + F / 30.0);
      test::write_fake(root / "boxes" / ("L" + std::to_string(int(Lx)) + "_F" + std::to_string(int(F))),
                       {0.3, 3.0, F, 1.0, V, 1.0, {Lx, 15.0, 15.0}}, rng, false);
    }
  test::write_heated_runs(root / "heated", rng);
  test::write_structure_runs(root / "grains", rng);
  return root;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// What gnuplot shows for one of the script's strings: its lines, unquoted, with the
// enhanced-text markup ({ } ^ _, a backslash escaping the next character) taken out.
std::vector<std::string> shown_lines(const std::string& quoted) {
  std::string s;
  const char q = quoted.front();
  for (std::size_t i = 1; i + 1 < quoted.size(); ++i) {
    if (q == '\'' && quoted[i] == '\'' && quoted[i + 1] == '\'')
      ++i;  // '' in '...'
    else if (q == '"' && quoted[i] == '\\' && quoted[i + 1] == 'n') {
      s += '\n';
      ++i;
      continue;
    } else if (q == '"' && quoted[i] == '\\')
      ++i;  // \\ and \" in "..."
    s += quoted[i];
  }
  std::vector<std::string> lines(1);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size())
      lines.back() += s[++i];
    else if (s[i] == '\n')
      lines.emplace_back();
    else if (std::string("{}^_").find(s[i]) == std::string::npos)
      lines.back() += s[i];
  }
  return lines;
}

// The strings a script shows: titles (of the figure and of each panel), axis labels, labels and
// legend entries (t '...').
std::vector<std::string> shown_strings(const std::string& gp) {
  static const std::regex re(
      R"((?:set (?:title|xlabel|ylabel)|multiplot layout \d+,\d+ title|set label \d+|\bt) ('(?:[^']|'')*'|"(?:[^"\\]|\\.)*"))");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(gp.begin(), gp.end(), re); it != std::sregex_iterator(); ++it)
    for (const auto& line : shown_lines((*it)[1].str()))
      if (!line.empty()) out.push_back(line);
  return out;
}

// The numeric rows of each gnuplot index block of a table.
std::vector<std::size_t> block_rows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::size_t> rows(1, 0);
  std::string line;
  int blank = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blank == 2 && rows.back() > 0) rows.push_back(0);
      continue;
    }
    blank = 0;
    if (line[0] != '#') ++rows.back();
  }
  if (rows.back() == 0) rows.pop_back();
  return rows;
}

// Every series the script plots from a table ('file' index N, '' index N, 'file' every ::R::R)
// has a row to draw. Returns what is missing.
std::vector<std::string> empty_series(const fs::path& dir, const std::string& gp) {
  static const std::regex re(R"('([^']*)' (index (\d+)|every ::(\d+)::\d+)?)");
  std::vector<std::string> missing;
  std::string file;
  for (auto it = std::sregex_iterator(gp.begin(), gp.end(), re); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1].str();
    if (!name.empty()) file = name;
    if (file.size() < 4 || file.compare(file.size() - 4, 4, ".dat") != 0) continue;
    const std::vector<std::size_t> rows = block_rows(dir / file);
    if ((*it)[3].matched) {
      const std::size_t b = std::stoul((*it)[3].str());
      if (b >= rows.size() || rows[b] == 0) missing.push_back(file + " index " + std::to_string(b));
    } else if ((*it)[4].matched) {
      std::size_t total = 0;
      for (auto r : rows) total += r;
      if (std::stoul((*it)[4].str()) >= total) missing.push_back(file + " row " + (*it)[4].str());
    } else if (rows.empty()) {
      missing.push_back(file);
    }
  }
  return missing;
}

bool has_text(const std::vector<std::string>& texts, const std::string& s) {
  return std::find(texts.begin(), texts.end(), s) != texts.end();
}

class FigureFiles : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    if (root_) fs::remove_all(*root_);
  }
  static void SetUpTestSuite() {
    if (!gnuplot_available() || !fs::exists(kPython)) return;
    root_ = new fs::path(fixture("figure_files"));
    FiguresOptions o;
    o.out = (*root_ / "figs").string();
    result_ = new FiguresResult(make_figures({(*root_ / "pulled").string(), (*root_ / "boxes").string(),
                                              (*root_ / "heated").string(), (*root_ / "grains").string()},
                                             o));
    std::string cmd = std::string(kPython) + " '" + INTRUDERMD_SOURCE_DIR + "/tests/python/svg_texts.py' '" +
                      o.out + "/texts.json'";
    for (const auto& f : result_->figures) cmd += " '" + o.out + "/" + f.name + ".svg'";
    svg_status_ = std::system((cmd + " 2> '" + o.out + "/svg_texts.err'").c_str());
    std::ifstream in(fs::path(o.out) / "texts.json");
    if (in) {
      const nlohmann::json j = nlohmann::json::parse(in);
      for (const auto& f : result_->figures)
        texts_[f.name] = j.value(o.out + "/" + f.name + ".svg", std::vector<std::string>{});
    }
  }
  void SetUp() override {
    const bool gnuplot = gnuplot_available(), python = fs::exists(kPython);
    if (gnuplot && python) return;
    const std::string what = !gnuplot ? "gnuplot with pngcairo and svg (tools/install_deps.sh figures)"
                                      : std::string(kPython) + " (Debian python3)";
    if (in_ci()) FAIL() << what << " is missing, and CI=true";
    GTEST_SKIP() << what << " is not installed: the figures are not rendered here";
  }
  // The checks of one rendering (each test process renders the fixture once).
  static void EveryFigureOfTheFixtureIsDrawn();
  static void PngAndSvgExistNonEmptyAndGnuplotSaidNothing();
  static void EverySvgParsesAndShowsTheScriptsTitlesLabelsAndLegend();
  static void EverySeriesTheScriptPlotsHasRows();
  static void PointsALogAxisCannotShowAreCountedOnTheFigure();
  static void PanelsKeepTheirOwnShortTitlesAndTsHasATickPerNoiseStrength();
  static fs::path out() { return *root_ / "figs"; }
  static const Figure& figure(const std::string& name) {
    for (const auto& f : result_->figures)
      if (f.name == name) return f;
    throw std::runtime_error("no figure " + name);
  }
  static const std::vector<std::string>& texts(const std::string& name) { return texts_[name]; }
  static inline fs::path* root_ = nullptr;
  static inline FiguresResult* result_ = nullptr;
  static inline int svg_status_ = -1;
  static inline std::map<std::string, std::vector<std::string>> texts_;
};

}  // namespace

void FigureFiles::EveryFigureOfTheFixtureIsDrawn() {
  std::vector<std::string> names;
  for (const auto& f : result_->figures) names.push_back(f.name);
  for (const char* want :
       {"fig1_phi0.1_k5", "fig2_phi0.1_k5", "fig2_phi0.3_k3_L30x15x15", "fig3_phi0.1",
        "fig3_phi0.3_L30x15x15", "fig3_phi0.3_L60x15x15", "fig3_boxes_phi0.3_k3", "fig4_k5", "fig5_phi0.1_k5",
        "fig5_phi0.4_k5", "ts_xi_phi0.3", "velocity_distribution", "cloud_phi0.1_k5_F10_map",
        "cloud_phi0.1_k5_F10_axis", "structure"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
}

void FigureFiles::PngAndSvgExistNonEmptyAndGnuplotSaidNothing() {
  ASSERT_TRUE(result_->gnuplot_found);
  for (const auto& f : result_->figures) {
    EXPECT_TRUE(f.rendered) << f.name << ": " << f.error;
    EXPECT_EQ(f.warnings, "") << f.name;
    for (const char* ext : {".png", ".svg"}) {
      const fs::path p = out() / (f.name + ext);
      ASSERT_TRUE(fs::exists(p)) << p;
      EXPECT_GT(fs::file_size(p), 1000u) << p;
    }
  }
  // No temporary image is left beside the figures.
  for (const auto& e : fs::directory_iterator(out()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

void FigureFiles::EverySvgParsesAndShowsTheScriptsTitlesLabelsAndLegend() {
  ASSERT_EQ(svg_status_, 0) << test::slurp(out() / "svg_texts.err");
  for (const auto& f : result_->figures) {
    const std::string gp = test::slurp(out() / (f.name + ".gp"));
    const std::vector<std::string> want = shown_strings(gp);
    EXPECT_GE(want.size(), 4u) << f.name << ": a title, two axis labels and a legend entry at least";
    for (const auto& s : want)
      EXPECT_TRUE(has_text(texts(f.name), s)) << f.name << ": no text \"" << s << "\"";
    for (const auto& s : texts(f.name)) {
      // Greek letters and ± are characters, not spelled out or in a Symbol font.
      for (const char* spelled : {"phi", "+-", "/Symbol", "beta", "gamma", "chi2"})
        EXPECT_EQ(s.find(spelled), std::string::npos) << f.name << ": \"" << s << "\"";
    }
  }
  EXPECT_TRUE(has_text(texts("fig4_k5"), "(a) against φ"));
  EXPECT_TRUE(has_text(texts("ts_xi_phi0.3"), "ξ"));
}

void FigureFiles::EverySeriesTheScriptPlotsHasRows() {
  for (const auto& f : result_->figures) {
    const std::string gp = test::slurp(out() / (f.name + ".gp"));
    EXPECT_EQ(empty_series(out(), gp), std::vector<std::string>{}) << f.name;
  }
}

TEST_F(FigureFiles, EachScriptRunsOnItsOwnWithoutWarnings) {
  // As a user runs them: `gnuplot NAME.gp` in the figure directory writes NAME.png, and with
  // fmt='svg' NAME.svg, and prints nothing.
  for (const auto& f : result_->figures)
    for (const std::string fmt : {"png", "svg"}) {
      const fs::path image = out() / (f.name + "." + fmt), err = out() / (f.name + ".err");
      fs::remove(image);
      const std::string cmd = "cd '" + out().string() + "' && gnuplot " +
                              (fmt == "svg" ? "-e \"fmt='svg'\" " : "") + "'" + f.name + ".gp' 2> '" +
                              err.string() + "'";
      EXPECT_EQ(std::system(cmd.c_str()), 0) << f.name;
      EXPECT_EQ(test::slurp(err), "") << f.name << " " << fmt;
      EXPECT_TRUE(fs::exists(image) && fs::file_size(image) > 1000u) << image;
      fs::remove(err);
    }
}

void FigureFiles::PointsALogAxisCannotShowAreCountedOnTheFigure() {
  const std::string note = "not shown on the log axes: 2 points of k = 3 with V_s ≤ 0 (F = 1, 3)";
  EXPECT_TRUE(has_text(texts("fig3_phi0.3_L30x15x15"),
                       "not shown on the log axes: 2 points of k = 3 with Vs ≤ 0 (F = 1, 3)"));
  EXPECT_NE(figure("fig3_phi0.3_L30x15x15").caption.find(note), std::string::npos);
  EXPECT_TRUE(has_text(texts("fig3_boxes_phi0.3_k3"),
                       "not shown on the log axes: 2 points of Lx = 30 with Vs ≤ 0 (F = 1, 3)"));
  // Where every V_s is positive there is no note.
  for (const char* name : {"fig3_phi0.3_L60x15x15", "fig3_phi0.1"}) {
    EXPECT_EQ(figure(name).caption.find("not shown"), std::string::npos) << name;
    for (const auto& s : texts(name)) EXPECT_EQ(s.find("not shown"), std::string::npos) << name;
  }
}

void FigureFiles::PanelsKeepTheirOwnShortTitlesAndTsHasATickPerNoiseStrength() {
  // Fig. 1: the shared part is the figure's title, each panel names only its force and frame.
  const auto& t1 = texts("fig1_phi0.1_k5");
  ASSERT_EQ(std::count_if(t1.begin(), t1.end(),
                          [](const std::string& s) { return s.rfind("(a) F = 10, ", 0) == 0; }),
            1);
  ASSERT_EQ(std::count_if(t1.begin(), t1.end(),
                          [](const std::string& s) { return s.rfind("(b) F = 316.228, ", 0) == 0; }),
            1);
  for (const auto& s : t1) {
    if (s.rfind("(a)", 0) == 0 || s.rfind("(b)", 0) == 0 || s.rfind("(c)", 0) == 0 ||
        s.rfind("(d)", 0) == 0) {
      EXPECT_LT(s.size(), 60u) << s;
    }
  }
  // T_s(xi): a tick label at each xi run, not the single decade tick of a short log axis.
  for (const char* tick : {"0.25", "0.5", "1", "2"})
    EXPECT_TRUE(has_text(texts("ts_xi_phi0.3"), tick)) << tick;
  // Fig. 5: the bars where the per-seed series are, and a statement where they are not.
  EXPECT_TRUE(has_text(texts("fig5_phi0.4_k5"), "late t ≥ 10: bootstrap median, expanded 95%"));
  EXPECT_TRUE(
      has_text(texts("fig5_phi0.1_k5"), "no late-time error bars: no per-seed series (seed_NNN.csv)"));
  EXPECT_NE(figure("fig5_phi0.1_k5").caption.find("no late-time error bars"), std::string::npos);
}

TEST_F(FigureFiles, RenderedFromTheFixtureWithTheirTextTheirSeriesAndTheirNotes) {
  {
    SCOPED_TRACE("every figure of the fixture is drawn");
    EveryFigureOfTheFixtureIsDrawn();
  }
  {
    SCOPED_TRACE("PNG and SVG exist, are not empty, and gnuplot said nothing");
    PngAndSvgExistNonEmptyAndGnuplotSaidNothing();
  }
  {
    SCOPED_TRACE("every SVG parses and shows the script's titles, labels and legend");
    EverySvgParsesAndShowsTheScriptsTitlesLabelsAndLegend();
  }
  {
    SCOPED_TRACE("every series the script plots has rows");
    EverySeriesTheScriptPlotsHasRows();
  }
  {
    SCOPED_TRACE("points a log axis cannot show are counted on the figure");
    PointsALogAxisCannotShowAreCountedOnTheFigure();
  }
  {
    SCOPED_TRACE("short panel titles, a tick per noise strength, Fig. 5's bars or their absence");
    PanelsKeepTheirOwnShortTitlesAndTsHasATickPerNoiseStrength();
  }
}
