// Extended-XYZ state files: exact round trip and refusal of bad files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "intrudermd/errors.hpp"
#include "intrudermd/state_file.hpp"
#include "support.hpp"

using namespace imd;
namespace fs = std::filesystem;

namespace {
std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("imd_state_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}
}  // namespace

TEST(StateFile, RoundTripIsBitIdentical) {
  System a = test::random_fluid(0.3, {10.0, 8.0, 9.0}, 0.1, 7, 3.0);
  assign_maxwell_spins(a, 0.7, 7);
  a.grains.ix[3] = -2;
  a.intruder.image = {1, -1, 4};
  a.intruder.v = {0.1, -0.2, 1.0 / 3.0};
  const std::string path = temp_path("rt.xyz");
  write_state(path, a, {{"Time", "1.5"}});
  System b = test::make_system(a.box.L, 0.1, 3.0);
  const StateInfo info = read_state(path, b);
  EXPECT_EQ(info.at("Time"), "1.5");
  ASSERT_EQ(b.grains.size(), a.grains.size());
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    EXPECT_EQ(b.grains.id[i], a.grains.id[i]);
    EXPECT_EQ(b.grains.x[i], a.grains.x[i]);
    EXPECT_EQ(b.grains.vy[i], a.grains.vy[i]);
    EXPECT_EQ(b.grains.wz[i], a.grains.wz[i]);
    EXPECT_EQ(b.grains.ix[i], a.grains.ix[i]);
  }
  EXPECT_EQ(b.intruder.x, a.intruder.x);
  EXPECT_EQ(b.intruder.v, a.intruder.v);
  EXPECT_EQ(b.intruder.w, a.intruder.w);
  EXPECT_EQ(b.intruder.image, a.intruder.image);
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
  System b = test::make_system(a.box.L, 0.1, 3.0);
  read_state(path, b);  // refuses positions outside the box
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
      if (inside) EXPECT_EQ(unwrapped(b, i, c), unwrapped(a, i, c));  // untouched, bit for bit
      else EXPECT_NEAR(unwrapped(b, i, c), unwrapped(a, i, c), 1e-12);
    }
  }
}

TEST(StateFile, RefusesOverlapsWrongColumnsAndMismatches) {
  System a = test::random_fluid(0.2, {10.0, 10.0, 10.0}, 0.0, 3);
  const std::string good = temp_path("good.xyz");
  write_state(good, a, {});
  // Core overlap: move grain 1 onto grain 0.
  System o = a;
  o.grains.x[1] = o.grains.x[0] + 0.5;
  if (o.grains.x[1] >= 10.0) o.grains.x[1] -= 10.0;
  o.grains.y[1] = o.grains.y[0];
  o.grains.z[1] = o.grains.z[0];
  const std::string overlap = temp_path("overlap.xyz");
  write_state(overlap, o, {});
  System b = test::make_system(a.box.L, 0.0);
  try {
    read_state(overlap, b);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("overlap.xyz"), std::string::npos);
  }
  // Wrong columns.
  {
    std::ifstream in(good);
    std::string n, header, rest, line;
    std::getline(in, n);
    std::getline(in, header);
    const std::string bad = temp_path("columns.xyz");
    std::ofstream out(bad);
    out << n << "\n" << "Lattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3\n";
    while (std::getline(in, line)) out << line << "\n";
    out.close();
    EXPECT_THROW(read_state(bad, b), InputError);
  }
  // A scene with an intruder reading a file without one, and another box.
  System withk = test::make_system(a.box.L, 0.0, 3.0);
  EXPECT_THROW(read_state(good, withk), InputError);
  System other = test::make_system({12.0, 10.0, 10.0}, 0.0);
  EXPECT_THROW(read_state(good, other), InputError);
  EXPECT_THROW(read_state(temp_path("missing.xyz"), b), InputError);
}
