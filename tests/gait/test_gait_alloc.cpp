// The 10 ms loop allocates nothing after construction: step() and replacePlan() (within the
// reserved plan capacity), counted through a replaced global operator new.

#include <gtest/gtest.h>

#include "plan_builder.hpp"
#include "wos/gait/gait_generator.hpp"
#include "wos_test_alloc.hpp"

using namespace wos;
using namespace wos::gait;

TEST(GaitAllocation, ControlLoopAllocatesNothing) {
  const FootstepPlan plan = gait::test::stairsPlan(4, 0.12);
  const std::vector<FootstepPlan> rests = gait::test::planRests(plan);
  GaitGenerator gen(plan);
  std::size_t next = 0, steps = 0;
  const wos::test::AllocationScope scope;
  while (!gen.finished()) {
    if (next < rests.size()) {
      const double ts = gen.firstStepTime() + plan.startTime(next + 2);
      if (gen.time() >= ts - 0.005) gen.replacePlan(rests[next++], ts);
    }
    const GaitSample& s = gen.step();
    ASSERT_EQ(s.qpStatus, qp::QpStatus::Optimal);
    ++steps;
  }
  EXPECT_EQ(scope.count(), 0u) << "over " << steps << " control steps and " << next
                               << " plan replacements";
  EXPECT_EQ(next, rests.size());
  EXPECT_GT(steps, 1000u);
}
