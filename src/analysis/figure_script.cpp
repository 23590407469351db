#include "figure_script.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "intrudermd/io/output_file.hpp"

namespace imd::analysis::figure {

namespace fs = std::filesystem;

std::string num(double v) {
  if (!std::isfinite(v)) return "NaN";
  char b[48];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string tag(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string phi_tag(double phi) { return tag(phi, 3); }

std::string box_title(const Box& b) {
  if (!std::isfinite(b[0])) return ", box unknown";
  return ", box " + tag(b[0], 6) + " × " + tag(b[1], 6) + " × " + tag(b[2], 6);
}

std::vector<std::string> file_names(const std::vector<std::pair<std::string, Box>>& items) {
  std::map<std::string, std::set<std::string>> boxes;
  for (const auto& [base, box] : items) boxes[base].insert(box_tag(box));
  std::vector<std::string> out;
  out.reserve(items.size());
  for (const auto& [base, box] : items)
    out.push_back(boxes[base].size() > 1 ? base + "_" + box_tag(box) : base);
  return out;
}

std::vector<std::string> group_names(const std::string& fig, const std::vector<ForceGroup>& groups) {
  std::vector<std::pair<std::string, Box>> items;
  items.reserve(groups.size());
  for (const auto& g : groups) items.push_back({fig + "_phi" + phi_tag(g.phi) + "_k" + tag(g.k), g.box});
  std::vector<std::string> names = file_names(items);
  // Groups that differ in the time step alone (a time-step check) take it in their names.
  std::map<std::string, int> uses;
  for (const auto& n : names) ++uses[n];
  for (std::size_t i = 0; i < names.size(); ++i)
    if (uses[names[i]] > 1 && std::isfinite(groups[i].dt)) names[i] += "_dt" + tag(groups[i].dt);
  return names;
}

const char* colour(std::size_t i) {
  static const char* c[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
                            "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#000000"};
  return c[i % (sizeof c / sizeof *c)];
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string literal(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::string("_^{}@&~").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string quoted_lines(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\n')
      out += "\\n";
    else if (c == '"' || c == '\\')
      out += std::string("\\") + c;
    else
      out += c;
  }
  return out + "\"";
}

std::string hidden_points_note(const std::string& series, const std::string& quantity,
                               const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::string> at;
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!(y[i] > 0.0)) at.push_back(tag(x[i]));
  if (at.empty()) return "";
  std::string list;
  for (std::size_t i = 0; i < at.size(); ++i) list += (i ? ", " : "") + at[i];
  return std::to_string(at.size()) + (at.size() == 1 ? " point" : " points") +
         (series.empty() ? "" : " of " + series) + " with " + quantity + " ≤ 0 (F = " + list + ")";
}

std::string hidden_points_line(const std::vector<std::string>& notes) {
  std::string line;
  for (const auto& n : notes)
    if (!n.empty()) line += (line.empty() ? "" : "; ") + n;
  return line.empty() ? "" : "not shown on the log axes: " + line;
}

std::string panel_margins(int title_lines, std::size_t key_rows) {
  // Margins count lines of the terminal's 12-point font; a key row at 10 points with gnuplot's
  // spacing takes about one line, the tic labels and the axis label three.
  char b[96];
  std::snprintf(b, sizeof b, "set tmargin %.1f\nset bmargin %.1f\n", 1.5 + 1.2 * title_lines,
                4.5 + static_cast<double>(key_rows));
  return b;
}

std::string preamble(const std::string& name, const std::string& caption, const Canvas& canvas) {
  const std::string size = std::to_string(canvas.width) + "," + std::to_string(canvas.height);
  return "# " + name + ": " + caption + "\n" + "# gnuplot " + name + ".gp writes " + name +
         ".png; gnuplot -e \"fmt='svg'\" " + name + ".gp writes " + name +
         ".svg\n"
         "if (!exists(\"fmt\")) fmt = 'png'\n"
         "if (!exists(\"out\")) out = '" +
         name +
         ".'.fmt\n"
         "set encoding utf8\n"
         "if (fmt eq 'svg') {\n"
         "  set terminal svg size " +
         size +
         " dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'\n"
         "} else {\n"
         "  set terminal pngcairo size " +
         size +
         " enhanced font 'DejaVu Sans,12'\n"
         "}\n"
         "set output out\n"
         "set key box opaque\n"
         "set grid back lc rgb '#dddddd'\n";
}

Writer::Writer(const FiguresOptions& o) : o_(o) { fs::create_directories(o.out); }

void Writer::table(Figure& f, const std::string& file, const std::string& text) {
  write_file_atomically((fs::path(o_.out) / file).string(), text);
  f.tables.push_back(file);
}

void Writer::script(Figure& f, const std::string& body, const Canvas& canvas) {
  write_file_atomically((fs::path(o_.out) / (f.name + ".gp")).string(),
                        preamble(f.name, f.caption, canvas) + body);
  figures.push_back(f);
}

namespace {

// A path as one shell word.
std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One script in one format: the image under a private temporary name, renamed into place when
// gnuplot exits 0 and wrote something. Returns gnuplot's messages; `ok` says whether it worked.
std::string render_one(const Figure& f, const std::string& fmt, const FiguresOptions& o, bool& ok) {
  const fs::path dir(o.out);
  const fs::path image = dir / (f.name + "." + fmt), log = dir / (f.name + "." + fmt + ".log");
  const fs::path tmp = private_temporary(image.string());
  fs::remove(image);
  // Scripts name their tables relative to the figure directory.
  const std::string cmd = "cd " + shell_word(o.out) + " && " + o.gnuplot + " -e " +
                          shell_word("fmt='" + fmt + "'; out='" + tmp.filename().string() + "'") + " " +
                          shell_word(f.name + ".gp") + " > " + shell_word(log.filename().string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  ok = rc == 0 && fs::exists(tmp) && fs::file_size(tmp, ec) > 0;
  if (ok) fs::rename(tmp, image);
  fs::remove(tmp, ec);
  std::string messages = slurp(log);
  fs::remove(log, ec);
  if (!ok && messages.empty())
    messages = "gnuplot exit status " + std::to_string(rc) + ", no " + fmt + " written";
  return messages;
}

}  // namespace

void render(std::vector<Figure>& figures, const FiguresOptions& o) {
  for (Figure& f : figures) {
    f.rendered = true;
    for (const std::string& fmt : kFormats) {
      bool ok = false;
      const std::string messages = render_one(f, fmt, o, ok);
      f.rendered = f.rendered && ok;
      if (!ok)
        f.error += fmt + ": " + messages;
      else if (!messages.empty())
        f.warnings += fmt + ": " + messages;
    }
  }
}

}  // namespace imd::analysis::figure
