// Checkpoint and restart (Engine::save_state / load_state, sim/checkpoint.cpp): a breaking
// cluster hitting the plate, stopped half-way, written to a file, restored into a freshly set-up
// engine and run on, ends bit for bit where the uninterrupted run ends, with one thread and two.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>

#include "core/errors.hpp"
#include "sim/impact.hpp"
#include "support/engine_compare.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
using test::expect_identical;

void restart_equals_uninterrupted(int threads) {
  const Scene scene = test::paper_scene();
  const Assembly a = test::lattice_cluster(4, 4);
  ImpactSetup s;
  s.velocity = 30;
  s.angle_deg = 50;
  s.end_time = 5e-5;
  s.threads = threads;
  s.parallel_min = 1;
  Engine whole = impact_engine(scene, a, s);
  whole.run();
  ASSERT_GT(whole.broken(FailureMode::tension) + whole.broken(FailureMode::compression) +
                whole.broken(FailureMode::shear), 0);  // the test covers broken bonds and new contacts

  Engine first = impact_engine(scene, a, s);
  const std::int64_t half = first.steps_planned() / 2;
  first.run_until({}, {}, [&] { return first.steps() >= half; });
  ASSERT_EQ(first.steps(), half);
  const std::string file =
      (std::filesystem::temp_directory_path() / ("dembreak_ckpt_" + std::to_string(getpid()) + ".h5")).string();
  {
    H5Writer out(file);
    first.save_state(out, "/state");
    out.commit();
  }
  Engine resumed = impact_engine(scene, a, s);
  {
    const H5Reader in(file);
    resumed.load_state(in, "/state");
  }
  std::filesystem::remove(file);
  EXPECT_EQ(resumed.steps(), half);
  resumed.run();
  expect_identical(whole, resumed);
}
}  // namespace

TEST(Checkpoint, RestartEqualsTheUninterruptedRunOneThread) { restart_equals_uninterrupted(1); }
TEST(Checkpoint, RestartEqualsTheUninterruptedRunTwoThreads) { restart_equals_uninterrupted(2); }

TEST(Checkpoint, AnotherRunsCheckpointIsRefused) {
  const Scene scene = test::paper_scene();
  ImpactSetup s;
  s.velocity = 10;
  s.end_time = 2e-5;
  Engine small = impact_engine(scene, test::lattice_cluster(3, 1), s);
  const std::string file =
      (std::filesystem::temp_directory_path() / ("dembreak_ckpt_other_" + std::to_string(getpid()) + ".h5")).string();
  {
    H5Writer out(file);
    small.save_state(out, "/state");
    out.commit();
  }
  Engine other = impact_engine(scene, test::lattice_cluster(4, 1), s);
  const H5Reader in(file);
  try {
    other.load_state(in, "/state");
    ADD_FAILURE() << "a checkpoint of 27 particles was accepted by a run of 64";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("attribute particles"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}
