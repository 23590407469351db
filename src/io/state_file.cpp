#include "intrudermd/io/state_file.hpp"

#include <unistd.h>

#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <thread>
#include <vector>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/io/output_file.hpp"

namespace imd {

namespace {

constexpr const char* kProperties =
    "species:S:1:pos:R:3:velo:R:3:omega:R:3:id:I:1:radius:R:1:mass:R:1:masses:R:1:momenta:R:3:map_shift:I:3";

// Appends the shortest exact text of x and a separator.
void put(std::string& s, double x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);
  s.append(b, r.ptr);
  s += ' ';
}
void put(std::string& s, long long x) {
  char b[24];
  const auto r = std::to_chars(b, b + sizeof b, x);
  s.append(b, r.ptr);
  s += ' ';
}

struct ParticleText {
  const char* species;
  const double* x;  // wrapped position
  const double* v;
  const double* w;
  std::uint32_t id;
  double radius, mass;
  const long long* image;
};

void put_row(std::string& s, const ParticleText& p) {
  s += p.species;
  s += ' ';
  for (int a = 0; a < 3; ++a) put(s, p.x[a]);
  for (int a = 0; a < 3; ++a) put(s, p.v[a]);
  for (int a = 0; a < 3; ++a) put(s, p.w[a]);
  put(s, static_cast<long long>(p.id));
  put(s, p.radius);
  put(s, p.mass);
  put(s, p.mass);
  for (int a = 0; a < 3; ++a) put(s, p.mass * p.v[a]);
  for (int a = 0; a < 3; ++a) put(s, p.image[a]);
  s.back() = '\n';
}

// Splits the comment line into key=value pairs (values may be double-quoted).
std::map<std::string, std::string> parse_header(const std::string& line) {
  std::map<std::string, std::string> kv;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t eq = line.find('=', i);
    if (eq == std::string::npos) break;
    const std::string key = line.substr(i, eq - i);
    std::string value;
    i = eq + 1;
    if (i < line.size() && line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      value = line.substr(i + 1, end == std::string::npos ? std::string::npos : end - i - 1);
      i = end == std::string::npos ? line.size() : end + 1;
    } else {
      const std::size_t end = line.find_first_of(" \t", i);
      value = line.substr(i, end == std::string::npos ? std::string::npos : end - i);
      i = end == std::string::npos ? line.size() : end;
    }
    kv[key] = value;
  }
  return kv;
}

std::vector<std::string_view> fields(const std::string& line) {
  std::vector<std::string_view> f;
  std::size_t i = 0;
  while (true) {
    i = line.find_first_not_of(" \t\r", i);
    if (i == std::string::npos) break;
    std::size_t end = line.find_first_of(" \t\r", i);
    if (end == std::string::npos) end = line.size();
    f.emplace_back(line.data() + i, end - i);
    i = end;
  }
  return f;
}

// What a column of the Properties header means to the reader.
enum class Role { Species, Position, Velocity, Spin, Id, Image, Radius, Mass, AseMass, Skip };

struct Column {
  std::string name;
  char type = 'R';
  int width = 1;
  std::size_t first = 0;  // index of its first field in a row
  Role role = Role::Skip;
};

struct KnownColumn {
  const char* name;
  char type;
  int width;
  Role role;
};
// `image` is this program's earlier name for map_shift; `masses` is ASE's name for mass;
// `momenta` is derived from velo and mass and therefore skipped.
constexpr KnownColumn kKnown[] = {
    {"species", 'S', 1, Role::Species}, {"pos", 'R', 3, Role::Position},  {"velo", 'R', 3, Role::Velocity},
    {"omega", 'R', 3, Role::Spin},      {"id", 'I', 1, Role::Id},         {"map_shift", 'I', 3, Role::Image},
    {"image", 'I', 3, Role::Image},     {"radius", 'R', 1, Role::Radius}, {"mass", 'R', 1, Role::Mass},
    {"masses", 'R', 1, Role::AseMass},  {"momenta", 'R', 3, Role::Skip},
};

const char* role_name(Role r) {
  switch (r) {
    case Role::Species:
      return "species:S:1";
    case Role::Position:
      return "pos:R:3";
    case Role::Velocity:
      return "velo:R:3";
    case Role::Spin:
      return "omega:R:3";
    case Role::Id:
      return "id:I:1";
    default:
      return "";
  }
}

std::vector<Column> parse_properties(const std::string& props, const std::string& where) {
  std::vector<std::string> parts;
  {
    std::stringstream ps(props);
    for (std::string x; std::getline(ps, x, ':');) parts.push_back(x);
  }
  if (parts.empty() || parts.size() % 3 != 0)
    throw InputError(where + ": Properties must be name:type:count triplets (got '" + props + "')");
  std::vector<Column> cols;
  std::size_t first = 0;
  bool seen[10] = {};
  for (std::size_t i = 0; i < parts.size(); i += 3) {
    Column c;
    c.name = parts[i];
    const std::string spec = parts[i] + ":" + parts[i + 1] + ":" + parts[i + 2];
    if (parts[i + 1].size() != 1 || std::string("SRIL").find(parts[i + 1][0]) == std::string::npos)
      throw InputError(where + ": column " + spec + ": the type must be S, R, I or L");
    c.type = parts[i + 1][0];
    const auto r = std::from_chars(parts[i + 2].data(), parts[i + 2].data() + parts[i + 2].size(), c.width);
    if (r.ec != std::errc() || r.ptr != parts[i + 2].data() + parts[i + 2].size() || c.width < 1 ||
        c.width > 1000)
      throw InputError(where + ": column " + spec + ": the count must be a whole number from 1 to 1000");
    c.first = first;
    first += static_cast<std::size_t>(c.width);
    for (const KnownColumn& k : kKnown) {
      if (c.name != k.name) continue;
      if (c.type != k.type || c.width != k.width)
        throw InputError(where + ": column " + spec + ": cannot map it, " + k.name + " must be " + k.name +
                         ":" + std::string(1, k.type) + ":" + std::to_string(k.width));
      c.role = k.role;
      const auto slot = static_cast<std::size_t>(k.role);
      if (k.role != Role::Skip && seen[slot])
        throw InputError(where + ": column " + spec + ": a second column for the same quantity");
      seen[slot] = true;
    }
    cols.push_back(c);
  }
  for (Role r : {Role::Species, Role::Position, Role::Velocity, Role::Spin, Role::Id})
    if (!seen[static_cast<std::size_t>(r)])
      throw InputError(where + ": no column " + std::string(role_name(r)) + " in Properties (got '" + props +
                       "')");
  return cols;
}

// Splits FILE@K: a name that exists as a whole is a file.
void split_spec(const std::string& spec, std::string& path, long long& frame, bool& chosen) {
  path = spec;
  frame = -1;
  chosen = false;
  const std::size_t at = spec.rfind('@');
  if (at == std::string::npos || std::filesystem::exists(spec)) return;
  const std::string k = spec.substr(at + 1);
  long long v = 0;
  const auto r = std::from_chars(k.data(), k.data() + k.size(), v);
  if (k.empty() || r.ec != std::errc() || r.ptr != k.data() + k.size()) return;
  path = spec.substr(0, at);
  frame = v;
  chosen = true;
}

std::string at_line(const std::string& path, std::size_t line) { return path + ":" + std::to_string(line); }

}  // namespace

std::string exact_number(double x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

void write_frame(std::FILE* f, const std::string& path, const System& sys, const StateInfo& info) {
  const Grains& g = sys.grains;
  const std::size_t n = g.size() + (sys.intruder.present ? 1 : 0);
  std::string s = std::to_string(n) + "\nLattice=\"";
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) put(s, a == b ? sys.box.L[a] : 0.0);
  s.back() = '"';
  s += " Properties=";
  s += kProperties;
  s += " pbc=\"T T T\"";
  for (const auto& [k, v] : info) {
    if (v.find_first_of("\"\n") != std::string::npos)
      throw std::logic_error("state header value with a quote: " + k);
    s += ' ' + k + (v.empty() || v.find(' ') != std::string::npos ? "=\"" + v + "\"" : "=" + v);
  }
  s += '\n';
  const auto flush = [&]() {
    if (std::fwrite(s.data(), 1, s.size(), f) != s.size())
      throw IoError(path + ": write failed (disk full?)");
    s.clear();
  };
  const double grain_radius = 0.5 * sys.grain_law.core;
  for (std::size_t i = 0; i < g.size(); ++i) {
    // Between list builds a grain may stand just outside the box (drift() does not wrap): the
    // file has it wrapped, with its image count to match.
    double r[3] = {g.x[i], g.y[i], g.z[i]};
    long long im[3] = {g.ix[i], g.iy[i], g.iz[i]};
    for (int a = 0; a < 3; ++a) im[a] += sys.box.wrap(r[a], a);
    const double v[3] = {g.vx[i], g.vy[i], g.vz[i]}, w[3] = {g.wx[i], g.wy[i], g.wz[i]};
    put_row(s, {kGrainSpecies, r, v, w, g.id[i], grain_radius, g.mass, im});
    if (s.size() > (1u << 16)) flush();
  }
  if (sys.intruder.present) {
    const Intruder& in = sys.intruder;
    const long long im[3] = {static_cast<long long>(in.image[0]), static_cast<long long>(in.image[1]),
                             static_cast<long long>(in.image[2])};
    put_row(s,
            {kIntruderSpecies, in.x.data(), in.v.data(), in.w.data(), in.id, 0.5 * in.diameter, in.mass, im});
  }
  flush();
}

std::string state_text(const System& sys, const StateInfo& info) {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* f = ::open_memstream(&buf, &size);
  if (!f) throw IoError("state text: open_memstream failed");
  try {
    write_frame(f, "state text", sys, info);
  } catch (...) {
    std::fclose(f);
    std::free(buf);
    throw;
  }
  std::fclose(f);
  std::string text(buf, size);
  std::free(buf);
  return text;
}

void write_state(const std::string& path, const System& sys, const StateInfo& info) {
  write_file_atomically(path, state_text(sys, info));
}

namespace {

// Where each complete frame of a state file starts, and how an incomplete last frame ends.
struct FrameStart {
  std::streamoff offset;  // byte offset of its count line
  std::size_t line;       // line number of its count line
};
struct FrameIndex {
  std::vector<FrameStart> starts;
  std::string torn;  // empty, or what is missing from a torn last frame
};

// Reads the count line of each frame and skips its rows, without parsing them.
FrameIndex index_frames(std::ifstream& in, const std::string& path) {
  FrameIndex index;
  std::vector<FrameStart>& starts = index.starts;
  std::string line;
  std::size_t lineno = 0;
  while (true) {
    const std::streamoff offset = in.tellg();
    if (!std::getline(in, line)) break;
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos && in.peek() == EOF)
      break;  // a final empty line
    std::size_t n = 0;
    const auto f = fields(line);
    const auto r = f.size() == 1 ? std::from_chars(f[0].data(), f[0].data() + f[0].size(), n)
                                 : std::from_chars_result{nullptr, std::errc::invalid_argument};
    if (r.ec != std::errc() || r.ptr != f[0].data() + f[0].size() || n == 0)
      throw InputError(at_line(path, lineno) + ": expected the particle count of frame " +
                       std::to_string(starts.size()));
    std::size_t got = 0;  // the comment line and the particle rows
    while (got < n + 1 && std::getline(in, line)) ++got;
    if (got < n + 1) {
      index.torn = "frame " + std::to_string(starts.size()) + " (line " + std::to_string(lineno) +
                   ") ends after " + std::to_string(got == 0 ? 0 : got - 1) + " of " + std::to_string(n) +
                   " particles";
      break;
    }
    starts.push_back({offset, lineno});
    lineno += n + 1;
  }
  return index;
}

// The index of the frame `want` (negative counts from the end) among the complete ones; a torn
// last frame is an error unless a complete frame is chosen explicitly.
std::size_t choose_frame(const FrameIndex& index, long long want, bool chosen, const std::string& path,
                         const std::string& spec) {
  const std::vector<FrameStart>& starts = index.starts;
  if (!index.torn.empty() && (!chosen || want < 0 || want >= static_cast<long long>(starts.size())))
    throw InputError(path + ": " + index.torn +
                     (starts.empty() ? ""
                                     : "; choose a complete frame with " + path + "@K, K from 0 to " +
                                           std::to_string(starts.size() - 1)));
  if (starts.empty()) throw InputError(path + ": no frame in the file");
  const long long count = static_cast<long long>(starts.size());
  const long long k = want < 0 ? count + want : want;
  if (k < 0 || k >= count)
    throw InputError(spec + ": frame " + std::to_string(want) + " does not exist; the file has " +
                     std::to_string(count) + " (0 to " + std::to_string(count - 1) + ", or -1 for the last)");
  return static_cast<std::size_t>(k);
}

void read_lattice(const std::string& text, const std::string& where, double (&lattice)[9]) {
  const auto f = fields(text);
  bool ok = f.size() == 9;
  for (std::size_t i = 0; ok && i < 9; ++i) {
    const auto r = std::from_chars(f[i].data(), f[i].data() + f[i].size(), lattice[i]);
    ok = r.ec == std::errc() && r.ptr == f[i].data() + f[i].size() && std::isfinite(lattice[i]);
  }
  if (!ok) throw InputError(where + ": Lattice must hold 9 finite numbers (got '" + text + "')");
}

void check_pbc(const std::string& text, const std::string& where) {
  const auto f = fields(text);
  for (std::size_t a = 0; a < 3; ++a)
    if (f.size() != 3 || (f[a] != "T" && f[a] != "1" && f[a] != "True" && f[a] != "true"))
      throw InputError(where + ": pbc must be \"T T T\" (the box is periodic in x, y and z; got '" + text +
                       "')");
}

// Reads the comment line: the lattice, the periodicity and the run's keys into `out`, and
// returns the columns of the Properties header.
std::vector<Column> read_comment_line(const std::string& line, const std::string& where, StateFrame& out) {
  auto header = parse_header(line);
  if (!header.count("Properties")) throw InputError(where + ": no Properties= on the comment line");
  if (!header.count("Lattice")) throw InputError(where + ": no Lattice= on the comment line");
  std::vector<Column> cols = parse_properties(header["Properties"], where);
  read_lattice(header["Lattice"], where, out.lattice);
  if (header.count("pbc")) check_pbc(header["pbc"], where);
  for (auto& [key, value] : header)
    if (key != "Lattice" && key != "Properties" && key != "pbc") out.info[key] = value;
  return cols;
}

bool read_species(std::string_view s, const std::string& cell) {
  if (s == kGrainSpecies || s == "G") return false;
  if (s == kIntruderSpecies) return true;
  throw InputError(cell + ": species '" + std::string(s) + "' is neither " + kGrainSpecies +
                   " (a grain) nor " + kIntruderSpecies + " (the intruder)");
}

// Component `a` of an integer column (the id or the image counts).
void read_whole_field(std::string_view t, const Column& c, int a, const std::string& cell, StateRow& p) {
  long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw InputError(cell + ": '" + std::string(t) + "' is not a whole number");
  if (c.role == Role::Id) {
    if (v < 0 || v > 0xffffffffLL)
      throw InputError(cell + ": id " + std::string(t) + " is outside 0..2^32-1");
    p.id = static_cast<std::uint32_t>(v);
  } else {
    if (v < -(1LL << 40) || v > (1LL << 40))
      throw InputError(cell + ": image count " + std::string(t) + " is absurd");
    p.image[a] = v;
  }
}

// Component `a` of a real column.
void read_real_field(std::string_view t, const Column& c, int a, const std::string& cell, StateRow& p) {
  double v = 0.0;
  // from_chars does not take a leading '+'; some writers put one.
  const char* b = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(b, t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw InputError(cell + ": '" + std::string(t) + "' is not a number");
  if (!std::isfinite(v)) throw InputError(cell + ": " + std::string(t) + " is not a finite number");
  switch (c.role) {
    case Role::Position:
      p.x[a] = v;
      break;
    case Role::Velocity:
      p.v[a] = v;
      break;
    case Role::Spin:
      p.w[a] = v;
      break;
    case Role::Radius:
      p.radius = v;
      break;
    case Role::Mass:
      p.mass = v;
      break;
    case Role::AseMass:
      p.ase_mass = v;
      break;
    default:
      break;
  }
}

// One particle row, on line `lineno` of `path`.
void read_row(const std::string& line, const std::vector<Column>& cols, std::size_t width,
              const std::string& path, std::size_t lineno, StateRow& p) {
  const auto f = fields(line);
  if (f.size() != width)
    throw InputError(at_line(path, lineno) + ": " + std::to_string(f.size()) +
                     " fields, the Properties header declares " + std::to_string(width));
  p.line = lineno;
  for (const Column& c : cols) {
    if (c.role == Role::Skip) continue;
    const std::string cell = at_line(path, lineno) + ": column " + c.name;
    if (c.role == Role::Species) {
      p.intruder = read_species(f[c.first], cell);
      continue;
    }
    for (int a = 0; a < c.width; ++a) {
      const std::string_view t = f[c.first + static_cast<std::size_t>(a)];
      if (c.type == 'I')
        read_whole_field(t, c, a, cell, p);
      else
        read_real_field(t, c, a, cell, p);
    }
  }
}

}  // namespace

StateFrame read_state_frame(const std::string& spec) {
  StateFrame out;
  long long want = -1;
  bool chosen = false;
  split_spec(spec, out.path, want, chosen);
  const std::string& path = out.path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the state file");
  const FrameIndex index = index_frames(in, path);
  out.frames = index.starts.size();
  out.frame = choose_frame(index, want, chosen, path, spec);
  in.clear();
  in.seekg(index.starts[out.frame].offset);
  std::size_t lineno = index.starts[out.frame].line;
  std::string line;
  std::getline(in, line);
  const std::size_t n = std::stoull(line);
  std::getline(in, line);
  ++lineno;
  const std::vector<Column> cols = read_comment_line(line, at_line(path, lineno), out);
  const std::size_t width = cols.back().first + static_cast<std::size_t>(cols.back().width);
  out.rows.resize(n);
  for (std::size_t row = 0; row < n; ++row) {
    std::getline(in, line);
    ++lineno;
    read_row(line, cols, width, path, lineno, out.rows[row]);
  }
  return out;
}

namespace {

void check_particle_count(const StateFrame& frame, const System& sys, std::size_t grain_count) {
  const std::size_t n = grain_count + (sys.intruder.present ? 1 : 0);
  if (frame.rows.size() != n)
    throw InputError(frame.path + ": " + std::to_string(frame.rows.size()) + " particles, the scene needs " +
                     std::to_string(n) + " (" + std::to_string(grain_count) + " grains" +
                     (sys.intruder.present ? " and the intruder)" : ")"));
}

void check_lattice(const StateFrame& frame, const System& sys) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double L = frame.lattice[3 * a + b], want = a == b ? sys.box.L[a] : 0.0;
      if (std::abs(L - want) > 1e-9 * sys.box.L[a])
        throw InputError(frame.path + ": Lattice entry " + std::to_string(3 * a + b + 1) + " is " +
                         exact_number(L) + ", the scene's box needs " + exact_number(want) + " (box " +
                         exact_number(sys.box.L[0]) + " x " + exact_number(sys.box.L[1]) + " x " +
                         exact_number(sys.box.L[2]) + ")");
    }
}

// Checks that row `p` is the scene's intruder: allowed, the only one, with id grain_count.
void check_intruder_row(const StateRow& p, const StateRow* first, const System& sys, std::size_t grain_count,
                        const std::string& at) {
  if (!sys.intruder.present)
    throw InputError(at + ": an intruder row (species " + std::string(kIntruderSpecies) +
                     "), the scene has none (k = 0)");
  if (first)
    throw InputError(at + ": a second intruder row (the first is on line " + std::to_string(first->line) +
                     ")");
  if (p.id != grain_count)
    throw InputError(at + ": column id: the intruder's id is " + std::to_string(p.id) + ", must be " +
                     std::to_string(grain_count) + " (grains are 0.." + std::to_string(grain_count - 1) +
                     ")");
}

// Checks that grain row `p`, the (gi+1)-th, fits the scene and has an id not seen before.
void check_grain_row(const StateRow& p, std::size_t gi, const std::vector<char>& seen, const System& sys,
                     std::size_t grain_count, const std::string& at) {
  if (gi >= grain_count)
    throw InputError(at + ": more than the scene's " + std::to_string(grain_count) + " grains" +
                     (sys.intruder.present ? " (the intruder row is missing)" : ""));
  if (p.id >= grain_count || seen[p.id])
    throw InputError(
        at + ": column id: grain id " + std::to_string(p.id) +
        (p.id >= grain_count ? " is outside 0.." + std::to_string(grain_count - 1) : " appears twice") +
        " (grain ids are 0.." + std::to_string(grain_count - 1) + ", each once)");
}

// Checks the row's position, radius and masses against the box and the scene's particles.
void check_row_against_scene(const StateRow& p, const System& sys, const std::string& at) {
  const double radius[2] = {0.5 * sys.grain_law.core, 0.5 * sys.intruder.diameter};
  const double mass[2] = {sys.grains.mass, sys.intruder.mass};
  const int kind = p.intruder ? 1 : 0;
  for (int a = 0; a < 3; ++a)
    if (!(p.x[a] >= 0.0 && p.x[a] < sys.box.L[a]))
      throw InputError(at + ": column pos: " + exact_number(p.x[a]) + " is outside the box [0, " +
                       exact_number(sys.box.L[a]) +
                       "); positions are written wrapped into the box, the crossings in map_shift");
  if (p.radius != 0.0 && std::abs(p.radius - radius[kind]) > 1e-6 * radius[kind])
    throw InputError(at + ": column radius: " + exact_number(p.radius) + ", the scene's " +
                     (p.intruder ? "intruder" : "grains") + " have " + exact_number(radius[kind]) +
                     " (half the core diameter)");
  for (const auto& [m, column] : {std::pair{p.mass, "mass"}, std::pair{p.ase_mass, "masses"}})
    if (m != 0.0 && std::abs(m - mass[kind]) > 1e-6 * mass[kind])
      throw InputError(at + ": column " + column + ": " + exact_number(m) + ", the scene's " +
                       (p.intruder ? "intruder" : "grains") + " have " + exact_number(mass[kind]));
}

void store_grain(const StateRow& p, std::size_t gi, Grains& g, const std::string& at) {
  g.id[gi] = p.id;
  g.x[gi] = p.x[0], g.y[gi] = p.x[1], g.z[gi] = p.x[2];
  g.vx[gi] = p.v[0], g.vy[gi] = p.v[1], g.vz[gi] = p.v[2];
  g.wx[gi] = p.w[0], g.wy[gi] = p.w[1], g.wz[gi] = p.w[2];
  for (int a = 0; a < 3; ++a)
    if (p.image[a] < INT32_MIN || p.image[a] > INT32_MAX)
      throw InputError(at + ": column map_shift: a grain's image count must fit 32 bits");
  g.ix[gi] = static_cast<std::int32_t>(p.image[0]);
  g.iy[gi] = static_cast<std::int32_t>(p.image[1]);
  g.iz[gi] = static_cast<std::int32_t>(p.image[2]);
}

void store_intruder(const StateRow& p, Intruder& it) {
  it.id = p.id;
  it.x = {p.x[0], p.x[1], p.x[2]};
  it.v = {p.v[0], p.v[1], p.v[2]};
  it.w = {p.w[0], p.w[1], p.w[2]};
  it.image = {p.image[0], p.image[1], p.image[2]};
}

}  // namespace

StateInfo read_state(const std::string& spec, System& sys, std::size_t grain_count) {
  const StateFrame frame = read_state_frame(spec);
  const std::string& path = frame.path;
  check_particle_count(frame, sys, grain_count);
  check_lattice(frame, sys);
  Grains& g = sys.grains;
  const double gmass = g.mass, inertia = g.inertia;
  g.resize(grain_count);
  g.mass = gmass;
  g.inertia = inertia;
  std::size_t gi = 0;
  const StateRow* intruder = nullptr;
  std::vector<char> seen(grain_count, 0);
  for (const StateRow& p : frame.rows) {
    const std::string at = at_line(path, p.line);
    if (p.intruder) {
      check_intruder_row(p, intruder, sys, grain_count, at);
      intruder = &p;
    } else {
      check_grain_row(p, gi, seen, sys, grain_count, at);
      seen[p.id] = 1;
    }
    check_row_against_scene(p, sys, at);
    if (p.intruder) continue;
    store_grain(p, gi, g, at);
    ++gi;
  }
  if (sys.intruder.present && !intruder)
    throw InputError(path + ": no intruder row (species " + std::string(kIntruderSpecies) +
                     "); the scene has one (k > 0)");
  if (intruder) store_intruder(*intruder, sys.intruder);
  const double gap = min_core_gap(sys);
  if (!(gap > 0.0))
    throw InputError(path + ": particles overlap their cores (smallest gap " + std::to_string(gap) + ")");
  return frame.info;
}

}  // namespace imd
