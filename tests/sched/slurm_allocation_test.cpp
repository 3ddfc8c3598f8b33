// The Slurm allocation as the srun launcher reads it: SLURM_JOB_CPUS_PER_NODE's compressed form.
#include "sched/slurm_allocation.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace sched {
namespace {

TEST(SlurmAllocation, CpusPerNodeExpandsRepeatsInNodeOrder) {
  EXPECT_EQ(parse_cpus_per_node("2"), (std::vector<int>{2}));
  EXPECT_EQ(parse_cpus_per_node("16(x2),8"), (std::vector<int>{16, 16, 8}));
  EXPECT_EQ(parse_cpus_per_node("4,36(x3)"), (std::vector<int>{4, 36, 36, 36}));
}

TEST(SlurmAllocation, AMalformedCpuListIsAnInputErrorQuotingIt) {
  for (const char* bad : {"", "x", "16(x2", "16(x0)", "0", "4,,4", "-2"}) {
    SCOPED_TRACE(bad);
    try {
      parse_cpus_per_node(bad);
      ADD_FAILURE() << "accepted";
    } catch (const drumix::Error& e) {
      EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace sched
