#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/errors.hpp"
#include "io/hdf5.hpp"

using namespace dembreak;
namespace fs = std::filesystem;

namespace {
std::string tmp(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("dembreak_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}
}  // namespace

TEST(Hdf5, RoundTripAndAtomicCommit) {
  const std::string path = tmp("a.h5");
  fs::remove(path);
  {
    H5Writer w(path);
    w.write_vec3("/particles/position", {Vec3(1, 2, 3), Vec3(4, 5, 6)});
    w.write_f64("/particles/radius", {0.5, 0.25});
    w.write_i64("/bonds/particles", {0, 1}, 2);
    w.write_u8("/bonds/intact", {1});
    w.attr("scene_name", std::string("paper"));
    w.attr("time_step", 6.06e-8);
    EXPECT_FALSE(fs::exists(path));  // nothing at the target until commit
    w.commit();
  }
  ASSERT_TRUE(fs::exists(path));
  H5Reader r(path);
  auto x = r.read_vec3("/particles/position", 2);
  EXPECT_EQ(x[1], Vec3(4, 5, 6));
  EXPECT_EQ(r.read_f64("/particles/radius")[1], 0.25);
  auto b = r.read_int("/bonds/particles", 1, 2);
  EXPECT_EQ(b[1], 1);
  EXPECT_EQ(r.read_int("/bonds/intact")[0], 1);  // u8 read as integer
  EXPECT_EQ(*r.attr_string("scene_name"), "paper");
  EXPECT_EQ(*r.attr_f64("time_step"), 6.06e-8);
  EXPECT_EQ(*r.attr_int("format_version"), hdf5_format_version);
  EXPECT_FALSE(r.attr_string("nothing").has_value());
}

TEST(Hdf5, UncommittedWriterLeavesNothing) {
  const std::string path = tmp("b.h5");
  fs::remove(path);
  {
    H5Writer w(path);
    w.write_f64("/x", {1.0});
  }
  EXPECT_FALSE(fs::exists(path));
  for (auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().string().find("b.h5.tmp"), std::string::npos);
}

TEST(Hdf5, ErrorsNameFileAndDataset) {
  const std::string path = tmp("c.h5");
  {
    H5Writer w(path);
    w.write_f64("/particles/radius", {1, 2, 3});
    w.write_f64_matrix("/particles/position", {1, 2, 3, 4}, 2, 2);
    w.commit();
  }
  H5Reader r(path);
  try {
    r.read_f64("/particles/mass");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": dataset /particles/mass: missing");
  }
  EXPECT_THROW(r.read_vec3("/particles/position"), InputError);
  EXPECT_THROW(r.read_f64("/particles/radius", 4), InputError);
  EXPECT_THROW(r.read_int("/particles/radius"), InputError);  // float is not an integer type
  EXPECT_THROW(H5Reader("/nonexistent.h5"), InputError);
  const std::string text = tmp("not.h5");
  { std::ofstream(text) << "hello"; }
  try {
    H5Reader bad(text);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), text + ": not an HDF5 file");
  }
}
