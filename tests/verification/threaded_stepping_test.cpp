// Threads inside a job: every thread count gives the same bits as one.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/parallel.h"

#include "oracle_beds.h"

namespace verification {
namespace {

// Threads inside a job (issue 13): 1, 2, 3 and 4 threads step a falling, piling bed of 1 728
// beads with rolling friction (history in both models) bit-identically (0.13 s: it piles up),
// through rebuilds, and an engine checkpointed on 2 threads continues on 3 exactly as one that
// never stopped.
TEST(ThreadedStepping, EveryThreadCountGivesTheSameBitsAsOne) {
  const dem::Scene scene = bidisperse_scene(false, 12);
  auto serial = dem::make_engine(scene);
  serial->run(3000);
  ASSERT_GT(serial->neighbour_builds(), 3u);
  ASSERT_GT(serial->contacts().size(), 800u);
  for (int threads : {2, 3, 4}) {
    auto threaded = dem::make_engine(scene);
    threaded->set_threads(threads);
    EXPECT_EQ(threaded->threads(), drumix::kHaveThreads ? threads : 1);
    threaded->run(3000);
    expect_identical(*serial, *threaded, std::to_string(threads) + " threads");
  }
  auto first = dem::make_engine(scene);
  first->set_threads(2);
  first->run(1300);
  auto resumed = dem::restore_engine(scene, first->state());
  resumed->set_threads(3);
  resumed->run(1700);
  expect_identical(*serial, *resumed, "2 threads, then resumed on 3");
  EXPECT_THROW(resumed->set_threads(0), drumix::Error);
}

}  // namespace
}  // namespace verification
