// Extended-XYZ state files: exact round trip, reading by the Properties header (any order, extra
// columns, the earlier format), frames of a trajectory, and every refusal of a bad file.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/state_file.hpp"
#include "support.hpp"

using namespace imd;
namespace fs = std::filesystem;

namespace {
std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("imd_state_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const auto& l : lines) out << l << "\n";
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> f;
  for (std::string x; in >> x;) f.push_back(x);
  return f;
}

std::string join(const std::vector<std::string>& f) {
  std::string s;
  for (const auto& x : f) s += (s.empty() ? "" : " ") + x;
  return s;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// A k = 3 fluid in a 10 x 8 x 9 box with spins, images and awkward numbers.
System awkward_fluid() {
  System a = test::random_fluid(0.3, {10.0, 8.0, 9.0}, 0.1, 7, 3.0);
  assign_maxwell_spins(a, 0.7, 7);
  a.grains.ix[3] = -2;
  a.grains.vx[0] = -0.0;
  a.grains.vy[0] = 5e-324;  // the smallest subnormal
  a.grains.vz[0] = 1e-310;
  a.grains.wx[1] = 1.0 / 3.0;
  a.grains.wy[1] = -std::numeric_limits<double>::max();
  a.intruder.image = {1, -1, 4};
  a.intruder.v = {0.1, -0.2, 1.0 / 3.0};
  return a;
}

System scene_like(const System& a) {
  return test::make_system(a.box.L, 0.1, a.intruder.present ? a.intruder.diameter : 0.0);
}

void expect_identical(const System& a, const System& b) {
  ASSERT_EQ(b.grains.size(), a.grains.size());
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    EXPECT_EQ(b.grains.id[i], a.grains.id[i]);
    const double* pa[] = {&a.grains.x[i],  &a.grains.y[i],  &a.grains.z[i],  &a.grains.vx[i], &a.grains.vy[i],
                          &a.grains.vz[i], &a.grains.wx[i], &a.grains.wy[i], &a.grains.wz[i]};
    const double* pb[] = {&b.grains.x[i],  &b.grains.y[i],  &b.grains.z[i],  &b.grains.vx[i], &b.grains.vy[i],
                          &b.grains.vz[i], &b.grains.wx[i], &b.grains.wy[i], &b.grains.wz[i]};
    for (int c = 0; c < 9; ++c) EXPECT_TRUE(same_bits(*pa[c], *pb[c])) << "grain " << i << " value " << c;
    EXPECT_EQ(b.grains.ix[i], a.grains.ix[i]);
    EXPECT_EQ(b.grains.iy[i], a.grains.iy[i]);
    EXPECT_EQ(b.grains.iz[i], a.grains.iz[i]);
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(same_bits(b.intruder.x[c], a.intruder.x[c]));
    EXPECT_TRUE(same_bits(b.intruder.v[c], a.intruder.v[c]));
    EXPECT_TRUE(same_bits(b.intruder.w[c], a.intruder.w[c]));
  }
  EXPECT_EQ(b.intruder.image, a.intruder.image);
  EXPECT_EQ(b.intruder.id, a.intruder.id);
}

// The InputError message of reading `path` into a scene like `a`.
std::string refusal(const std::string& path, const System& a, std::size_t grains) {
  System b = scene_like(a);
  try {
    read_state(path, b, grains);
  } catch (const InputError& e) { return e.what(); }
  return "(accepted)";
}

// A copy of the good file `from` with field `column` (0-based) of particle row `row` set to `value`.
std::string with_field(const std::string& from, const std::string& name, std::size_t row, std::size_t column,
                       const std::string& value) {
  auto l = lines_of(from);
  auto f = split(l[2 + row]);
  f[column] = value;
  l[2 + row] = join(f);
  const std::string path = temp_path(name);
  write_lines(path, l);
  return path;
}

constexpr std::size_t kSpecies = 0, kPos = 1, kVelo = 4, kOmega = 7, kId = 10, kRadius = 11, kMass = 12;
}  // namespace

TEST(StateFile, RoundTripIsBitIdentical) {
  const System a = awkward_fluid();
  const std::string path = temp_path("rt.xyz");
  write_state(path, a, {{"Time", "1.5"}, {"prep_key", "v1 box=10,8,9 N=3"}});
  System b = scene_like(a);
  const StateInfo info = read_state(path, b, a.grains.size());
  EXPECT_EQ(info.at("Time"), "1.5");
  EXPECT_EQ(info.at("prep_key"), "v1 box=10,8,9 N=3");
  expect_identical(a, b);
}

TEST(StateFile, WritesTheColumnsAseAndOvitoMap) {
  const System a = awkward_fluid();
  const std::string path = temp_path("columns.xyz");
  write_state(path, a, {{"Time", "2"}});
  const auto l = lines_of(path);
  ASSERT_EQ(l.size(), a.grains.size() + 3);
  EXPECT_EQ(l[0], std::to_string(a.grains.size() + 1));
  EXPECT_NE(l[1].find("Lattice=\"10 0 0 0 8 0 0 0 9\""), std::string::npos) << l[1];
  EXPECT_NE(l[1].find("pbc=\"T T T\""), std::string::npos);
  EXPECT_NE(
      l[1].find("Properties=species:S:1:pos:R:3:velo:R:3:omega:R:3:id:I:1:radius:R:1:mass:R:1:masses:R:1:"
                "momenta:R:3:map_shift:I:3"),
      std::string::npos)
      << l[1];
  const auto grain = split(l[2]), intruder = split(l.back());
  EXPECT_EQ(grain[kSpecies], "Ar");
  EXPECT_EQ(grain[kRadius], "0.5");
  EXPECT_EQ(grain[kMass], "1");
  EXPECT_EQ(intruder[kSpecies], "I");
  EXPECT_EQ(intruder[kRadius], "1.5");
  EXPECT_EQ(intruder[kMass], "27");
  EXPECT_EQ(intruder[kId], std::to_string(a.grains.size()));
  EXPECT_EQ(join({intruder[17], intruder[18], intruder[19]}), "1 -1 4");
}

// Between list builds drift() leaves grains where they move, up to half the skin outside the
// box: the file holds them wrapped, with image counts that keep the unwrapped position.
TEST(StateFile, GrainsOutsideTheBoxAreWrittenWrapped) {
  System a = test::random_fluid(0.3, {10.0, 8.0, 9.0}, 0.1, 7, 3.0);
  // A rigid shift (no gap changes) takes the grains near two faces out of the box, as drift()
  // would leave them; the intruder is wrapped every step, so it is wrapped here too.
  const double sx = -0.1, sy = 0.05;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    a.grains.x[i] += sx;
    a.grains.y[i] += sy;
    outside += a.grains.x[i] < 0.0 || a.grains.y[i] >= a.box.L[1];
  }
  a.intruder.x[0] += sx, a.intruder.x[1] += sy;
  for (int c = 0; c < 3; ++c) a.intruder.image[c] += a.box.wrap(a.intruder.x[c], c);
  ASSERT_GT(outside, 0u);
  const std::string path = temp_path("outside.xyz");
  write_state(path, a, {});
  System b = scene_like(a);
  read_state(path, b, a.grains.size());  // refuses positions outside the box
  ASSERT_EQ(b.grains.size(), a.grains.size());
  const auto unwrapped = [](const System& s, std::size_t i, int c) {
    const imd::Grains& g = s.grains;
    const double x = c == 0 ? g.x[i] : (c == 1 ? g.y[i] : g.z[i]);
    const int n = c == 0 ? g.ix[i] : (c == 1 ? g.iy[i] : g.iz[i]);
    return x + n * s.box.L[c];
  };
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    const bool inside = a.grains.x[i] >= 0.0 && a.grains.y[i] < a.box.L[1];
    for (int c = 0; c < 3; ++c) {
      if (inside)
        EXPECT_EQ(unwrapped(b, i, c), unwrapped(a, i, c));  // untouched, bit for bit
      else
        EXPECT_NEAR(unwrapped(b, i, c), unwrapped(a, i, c), 1e-12);
    }
  }
}

// The user's tools reorder columns and add their own: the reader goes by the Properties header.
TEST(StateFile, ReadsAnyColumnOrderAndSkipsExtraColumns) {
  const System a = awkward_fluid();
  const std::string good = temp_path("order_good.xyz");
  write_state(good, a, {{"Time", "0"}});
  auto l = lines_of(good);
  // New order: id, extra real pair, pos, species, a text column, omega, map_shift, velo.
  const std::string props =
      "Properties=id:I:1:colour:R:2:pos:R:3:species:S:1:tag:S:1:omega:R:3:map_shift:I:3:velo:R:3";
  const std::size_t p = l[1].find("Properties=");
  l[1] = l[1].substr(0, p) + props + l[1].substr(l[1].find(' ', p));
  for (std::size_t r = 2; r < l.size(); ++r) {
    const auto f = split(l[r]);
    l[r] = join({f[10], "0.25", "-1", f[1], f[2], f[3], f[0], "x", f[7], f[8], f[9], f[17], f[18], f[19],
                 f[4], f[5], f[6]});
  }
  const std::string path = temp_path("order.xyz");
  write_lines(path, l);
  System b = scene_like(a);
  read_state(path, b, a.grains.size());
  expect_identical(a, b);
}

// Files written before the columns ASE and OVITO map (species G, image flags): committed
// fixtures, a final state and a prepared-state cache entry of a k = 3 scene in an 8 x 7 x 7 box.
TEST(StateFile, ReadsTheEarlierFormat) {
  for (const char* name : {"state_v0_final_k3.xyz", "state_v0_prepared_k3.xyz"}) {
    const std::string path = std::string(INTRUDERMD_SOURCE_DIR) + "/tests/data/" + name;
    const auto l = lines_of(path);
    ASSERT_GT(l.size(), 3u) << path;
    ASSERT_NE(l[1].find("Properties=id:I:1:species:S:1:pos:R:3:velo:R:3:omega:R:3:image:I:3"),
              std::string::npos);
    System b = test::make_system({8.0, 7.0, 7.0}, 0.1, 3.0);
    b.intruder.mass = 27.0;
    const StateInfo info = read_state(path, b, 48);
    EXPECT_EQ(b.grains.size(), 48u);
    EXPECT_EQ(b.intruder.id, 48u);
    // Every grain row's numbers, bit for bit as strtod reads the text.
    std::size_t checked = 0;
    for (std::size_t r = 2; r < l.size(); ++r) {
      const auto f = split(l[r]);
      if (f[1] != "G") continue;
      const std::size_t i = checked++;
      EXPECT_EQ(b.grains.id[i], std::stoul(f[0]));
      EXPECT_TRUE(same_bits(b.grains.x[i], std::strtod(f[2].c_str(), nullptr)));
      EXPECT_TRUE(same_bits(b.grains.vz[i], std::strtod(f[7].c_str(), nullptr)));
      EXPECT_TRUE(same_bits(b.grains.wy[i], std::strtod(f[9].c_str(), nullptr)));
      EXPECT_EQ(b.grains.iz[i], std::stoi(f[13]));
    }
    EXPECT_EQ(checked, 48u);
    if (std::string(name).find("prepared") != std::string::npos) {
      EXPECT_EQ(info.at("fluid"), "T");
      EXPECT_EQ(info.at("prep_key").substr(0, 16), "v1 box=8,7,7 N=4");
    }
  }
}

// Any frame of a multi-frame file is a state: the last by default, FILE@K for frame K.
TEST(StateFile, ChoosesAFrameOfATrajectory) {
  System a = awkward_fluid();
  const std::string path = temp_path("traj.xyz");
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_TRUE(f);
  std::vector<System> frames;
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < a.grains.size(); ++i) a.grains.vx[i] += 1.0;
    frames.push_back(a);
    write_frame(f, path, a, {{"Time", exact_number(0.75 * k)}});
  }
  std::fclose(f);
  for (const auto& [spec, k] : std::vector<std::pair<std::string, int>>{{path, 2},
                                                                        {path + "@0", 0},
                                                                        {path + "@1", 1},
                                                                        {path + "@2", 2},
                                                                        {path + "@-1", 2},
                                                                        {path + "@-3", 0}}) {
    System b = scene_like(a);
    const StateInfo info = read_state(spec, b, a.grains.size());
    EXPECT_EQ(info.at("Time"), exact_number(0.75 * k)) << spec;
    expect_identical(frames[static_cast<std::size_t>(k)], b);
  }
  EXPECT_NE(refusal(path + "@3", a, a.grains.size()).find("frame 3 does not exist; the file has 3"),
            std::string::npos);
  EXPECT_NE(refusal(path + "@-4", a, a.grains.size()).find("does not exist"), std::string::npos);
  // A torn last frame (a run killed while writing it): the default refuses and names the
  // complete frames; an earlier frame is still readable.
  auto l = lines_of(path);
  l.resize(l.size() - 5);
  const std::string torn = temp_path("torn.xyz");
  write_lines(torn, l);
  const std::string m = refusal(torn, a, a.grains.size());
  EXPECT_NE(m.find("torn.xyz: frame 2"), std::string::npos) << m;
  EXPECT_NE(m.find("@K, K from 0 to 1"), std::string::npos) << m;
  System b = scene_like(a);
  read_state(torn + "@1", b, a.grains.size());
  expect_identical(frames[1], b);
}

// Each refusal names the file (and line and column where there is one).
TEST(StateFile, RefusesWhatDoesNotFitTheScene) {
  const System a = awkward_fluid();
  const std::size_t n = a.grains.size();
  const std::string good = temp_path("good.xyz");
  write_state(good, a, {});
  ASSERT_EQ(refusal(good, a, n), "(accepted)");
  const auto has = [](const std::string& m, const std::string& what) {
    return m.find(what) != std::string::npos ? ::testing::AssertionSuccess()
                                             : ::testing::AssertionFailure() << m;
  };
  // Particle count against the scene's.
  EXPECT_TRUE(has(refusal(good, a, n + 5), "good.xyz: " + std::to_string(n + 1) +
                                               " particles, the scene needs " + std::to_string(n + 6) + " (" +
                                               std::to_string(n + 5) + " grains and the intruder)"));
  // Non-finite numbers, by column and line.
  EXPECT_TRUE(has(refusal(with_field(good, "nan_v.xyz", 4, kVelo + 1, "nan"), a, n),
                  "nan_v.xyz:7: column velo: nan is not a finite"));
  EXPECT_TRUE(has(refusal(with_field(good, "inf_w.xyz", 0, kOmega + 2, "-inf"), a, n),
                  "inf_w.xyz:3: column omega: -inf is not a finite"));
  EXPECT_TRUE(has(refusal(with_field(good, "nan_x.xyz", 1, kPos, "NaN"), a, n),
                  "nan_x.xyz:4: column pos: NaN is not a finite"));
  EXPECT_TRUE(has(refusal(with_field(good, "word.xyz", 1, kVelo, "fast"), a, n),
                  "word.xyz:4: column velo: 'fast' is not a number"));
  // Outside the box.
  EXPECT_TRUE(has(refusal(with_field(good, "out.xyz", 2, kPos + 1, "8"), a, n),
                  "out.xyz:5: column pos: 8 is outside the box [0, 8)"));
  EXPECT_TRUE(has(refusal(with_field(good, "neg.xyz", 2, kPos, "-0.5"), a, n),
                  "neg.xyz:5: column pos: -0.5 is outside"));
  // Ids: a duplicate, one out of range, the intruder's.
  EXPECT_TRUE(has(refusal(with_field(good, "dup.xyz", 1, kId, split(lines_of(good)[2])[kId]), a, n),
                  "dup.xyz:4: column id: grain id"));
  EXPECT_TRUE(has(refusal(with_field(good, "dup.xyz", 1, kId, split(lines_of(good)[2])[kId]), a, n),
                  "appears twice"));
  EXPECT_TRUE(
      has(refusal(with_field(good, "big_id.xyz", 0, kId, std::to_string(n + 7)), a, n), "is outside 0.."));
  EXPECT_TRUE(has(refusal(with_field(good, "int_id.xyz", n, kId, "0"), a, n),
                  "the intruder's id is 0, must be " + std::to_string(n)));
  EXPECT_TRUE(
      has(refusal(with_field(good, "neg_id.xyz", 0, kId, "-1"), a, n), "column id: id -1 is outside"));
  // Species: unknown, an intruder too many, none where the scene has one, one where it has none.
  EXPECT_TRUE(has(refusal(with_field(good, "sp.xyz", 3, kSpecies, "X"), a, n),
                  "sp.xyz:6: column species: species 'X' is neither Ar"));
  {
    std::string two = good;
    for (const auto& [c, v] : std::vector<std::pair<std::size_t, std::string>>{
             {kSpecies, "I"}, {kId, std::to_string(n)}, {kRadius, "1.5"}, {kMass, "27"}, {kMass + 1, "27"}})
      two = with_field(two, "two_i.xyz", 3, c, v);
    EXPECT_TRUE(has(refusal(two, a, n), "two_i.xyz:" + std::to_string(n + 3) +
                                            ": a second intruder row (the first is on line 6)"));
  }
  {
    std::string as_grain = good;
    for (const auto& [c, v] : std::vector<std::pair<std::size_t, std::string>>{
             {kSpecies, "Ar"}, {kRadius, "0.5"}, {kMass, "1"}, {kMass + 1, "1"}})
      as_grain = with_field(as_grain, "as_grain.xyz", n, c, v);
    EXPECT_TRUE(has(refusal(as_grain, a, n), "as_grain.xyz:" + std::to_string(n + 3) +
                                                 ": more than the scene's " + std::to_string(n) +
                                                 " grains (the intruder row is missing)"));
    auto l = lines_of(good);
    l.pop_back();
    l[0] = std::to_string(n);
    write_lines(temp_path("no_i.xyz"), l);
    System b = scene_like(a);
    try {
      read_state(temp_path("no_i.xyz"), b, n);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) { EXPECT_TRUE(has(e.what(), "particles, the scene needs")); }
    System none = test::make_system(a.box.L, 0.1);
    try {
      read_state(good, none, n + 1);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(has(e.what(), "an intruder row (species I), the scene has none (k = 0)"));
    }
  }
  // Masses and radii of another scene (an intruder of k = 5 reading a k = 3 file).
  {
    System k5 = test::make_system(a.box.L, 0.1, 5.0);
    try {
      read_state(good, k5, n);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(has(e.what(), "column radius: 1.5, the scene's intruder have 2.5"));
    }
    EXPECT_TRUE(has(refusal(with_field(good, "mass.xyz", 0, kMass, "2"), a, n),
                    "mass.xyz:3: column mass: 2, the scene's grains have 1"));
  }
  // The box.
  {
    System other = test::make_system({12.0, 8.0, 9.0}, 0.1, 3.0);
    try {
      read_state(good, other, n);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(has(e.what(), "good.xyz: Lattice entry 1 is 10, the scene's box needs 12"));
    }
    auto l = lines_of(good);
    l[1].replace(l[1].find("pbc=\"T T T\""), 11, "pbc=\"T T F\"");
    write_lines(temp_path("pbc.xyz"), l);
    EXPECT_TRUE(has(refusal(temp_path("pbc.xyz"), a, n), "pbc.xyz:2: pbc must be \"T T T\""));
  }
  // Overlapping cores.
  {
    System o = a;
    o.grains.x[1] = o.grains.x[0] + 0.5;
    if (o.grains.x[1] >= o.box.L[0]) o.grains.x[1] -= o.box.L[0];
    o.grains.y[1] = o.grains.y[0];
    o.grains.z[1] = o.grains.z[0];
    const std::string overlap = temp_path("overlap.xyz");
    write_state(overlap, o, {});
    EXPECT_TRUE(has(refusal(overlap, a, n), "overlap.xyz: particles overlap their cores"));
  }
  EXPECT_TRUE(has(refusal(temp_path("missing.xyz"), a, n), "missing.xyz: cannot open"));
}

TEST(StateFile, RefusesRowsAndColumnsItCannotMap) {
  const System a = awkward_fluid();
  const std::size_t n = a.grains.size();
  const std::string good = temp_path("good_cols.xyz");
  write_state(good, a, {});
  const auto has = [](const std::string& m, const std::string& what) {
    return m.find(what) != std::string::npos ? ::testing::AssertionSuccess()
                                             : ::testing::AssertionFailure() << m;
  };
  // A 23rd field on one row, and a row one short.
  {
    auto l = lines_of(good);
    l[5] += " 7";
    write_lines(temp_path("extra_field.xyz"), l);
    EXPECT_TRUE(has(refusal(temp_path("extra_field.xyz"), a, n),
                    "extra_field.xyz:6: 21 fields, the Properties header declares 20"));
    l = lines_of(good);
    l[3] = l[3].substr(0, l[3].rfind(' '));
    write_lines(temp_path("short_row.xyz"), l);
    EXPECT_TRUE(has(refusal(temp_path("short_row.xyz"), a, n), "short_row.xyz:4: 19 fields"));
  }
  const auto with_properties = [&](const std::string& name, const std::string& from, const std::string& to) {
    auto l = lines_of(good);
    const std::size_t p = l[1].find(from);
    EXPECT_NE(p, std::string::npos);
    l[1].replace(p, from.size(), to);
    write_lines(temp_path(name), l);
    return temp_path(name);
  };
  EXPECT_TRUE(has(refusal(with_properties("pos2.xyz", "pos:R:3", "pos:R:2:foo:R:1"), a, n),
                  "pos2.xyz:2: column pos:R:2: cannot map it, pos must be pos:R:3"));
  EXPECT_TRUE(has(refusal(with_properties("velS.xyz", "velo:R:3", "velo:S:3"), a, n),
                  "column velo:S:3: cannot map it"));
  EXPECT_TRUE(has(refusal(with_properties("novelo.xyz", "velo:R:3", "vvv:R:3"), a, n),
                  "novelo.xyz:2: no column velo:R:3"));
  EXPECT_TRUE(has(refusal(with_properties("noid.xyz", "id:I:1", "idx:I:1"), a, n), "no column id:I:1"));
  EXPECT_TRUE(has(refusal(with_properties("twice.xyz", "masses:R:1", "radius:R:1"), a, n),
                  "a second column for the same quantity"));
  EXPECT_TRUE(has(refusal(with_properties("images.xyz", "map_shift:I:3", "image:I:3"), a, n), "(accepted)"));
  EXPECT_TRUE(
      has(refusal(with_properties("type.xyz", "pos:R:3", "pos:Q:3"), a, n), "the type must be S, R, I or L"));
  EXPECT_TRUE(
      has(refusal(with_properties("triplet.xyz", "pos:R:3:", "pos:R:"), a, n), "name:type:count triplets"));
  {
    auto l = lines_of(good);
    l[0] = "many";
    write_lines(temp_path("count.xyz"), l);
    EXPECT_TRUE(has(refusal(temp_path("count.xyz"), a, n), "count.xyz:1: expected the particle count"));
  }
}
