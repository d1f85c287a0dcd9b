// The batch handoff between two threads: everything in order, exactly once,
// and an error on the worker's side out on the producer's.
#include "core/batch_worker.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace tsp {
namespace {

struct Numbers {
  std::vector<int> values;
  void clear() { values.clear(); }
};

TEST(BatchWorker, TheWorkerGetsEveryItemOnceInOrder) {
  std::vector<int> seen;  // the worker's; read after finish()
  std::size_t batches = 0;
  {
    BatchWorker<Numbers> worker([&](const Numbers& b) {
      seen.insert(seen.end(), b.values.begin(), b.values.end());
      ++batches;
    });
    for (int i = 0; i < 10007; ++i) {
      worker.filling().values.push_back(i);
      if (worker.filling().values.size() == 100) worker.hand_over();
    }
    worker.finish();
  }
  ASSERT_EQ(seen.size(), 10007u);
  for (int i = 0; i < 10007; ++i)
    ASSERT_EQ(seen[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(batches, 101u);  // 100 full, the 7 left by finish()
}

TEST(BatchWorker, AnErrorOfTheWorkerComesOutOfTheProducersNextCall) {
  int done = 0;
  BatchWorker<Numbers> worker([&](const Numbers& b) {
    if (!b.values.empty() && b.values.front() == 3) throw std::runtime_error("disk full");
    ++done;
  });
  bool thrown = false;
  try {
    for (int i = 0; i < 100; ++i) {
      worker.filling().values.push_back(i);
      worker.hand_over();  // batch i
    }
    worker.finish();
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_STREQ(e.what(), "disk full");
  }
  EXPECT_TRUE(thrown);
  EXPECT_EQ(done, 3);  // batches 0..2; none after the failure
}

TEST(BatchWorker, DestroyedWithoutFinishItStopsCleanly) {
  int done = 0;
  {
    BatchWorker<Numbers> worker([&](const Numbers&) { ++done; });
    worker.filling().values.push_back(1);
    worker.hand_over();
    worker.filling().values.push_back(2);  // never handed over: dropped
  }
  EXPECT_EQ(done, 1);
}

}  // namespace
}  // namespace tsp
