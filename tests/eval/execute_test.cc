// The execute step of rsim eval, with workers that need no simulator: every item runs exactly
// once for any number of workers, workers are made lazily, a failing worker stops the run with
// its message, an interrupt starts nothing more, and an interrupted episode is not reported.

#include "eval/execute.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>

#include "core/error.h"

namespace rsim::eval {
namespace {

using ::testing::HasSubstr;

// Episode `item` succeeds when it is even; `fail_on` throws, `interrupt_on` comes back
// interrupted, as EpisodeRunner does when its stop flag is set mid-episode.
class FakeWorker : public EpisodeWorker {
 public:
  explicit FakeWorker(long fail_on = -1, long interrupt_on = -1)
      : fail_on_(fail_on), interrupt_on_(interrupt_on) {}
  EpisodeRecord Run(std::size_t item) override {
    if (static_cast<long>(item) == fail_on_)
      throw std::runtime_error("boom on " + std::to_string(item));
    EpisodeRecord r{"t", static_cast<int>(item), {}};
    r.result.seed = 1000 + item;
    r.result.success = item % 2 == 0;
    r.result.interrupted = static_cast<long>(item) == interrupt_on_;
    return r;
  }

 private:
  long fail_on_, interrupt_on_;
};

struct Collected {
  std::mutex mutex;
  std::multiset<std::size_t> items;
  std::function<void(std::size_t, EpisodeRecord)> Sink() {
    return [this](std::size_t item, EpisodeRecord record) {
      EXPECT_EQ(record.index, static_cast<int>(item));
      std::lock_guard<std::mutex> lock(mutex);
      items.insert(item);
    };
  }
};

TEST(ExecuteTest, EveryItemRunsOnceForAnyNumberOfWorkers) {
  for (int jobs : {1, 2, 4}) {
    Collected done;
    std::atomic<int> made{0};
    ExecuteEpisodes(
        23, {.jobs = jobs},
        [&](int) {
          ++made;
          return std::make_unique<FakeWorker>();
        },
        done.Sink());
    EXPECT_EQ(done.items.size(), 23u) << jobs << " workers";
    EXPECT_EQ(std::set<std::size_t>(done.items.begin(), done.items.end()).size(), 23u);
    EXPECT_LE(made.load(), jobs);
  }
}

TEST(ExecuteTest, NoItemsMakeNoWorker) {
  Collected done;
  int made = 0;
  ExecuteEpisodes(
      0, {.jobs = 3},
      [&](int) {
        ++made;
        return std::make_unique<FakeWorker>();
      },
      done.Sink());
  EXPECT_EQ(made, 0);
  EXPECT_TRUE(done.items.empty());
}

TEST(ExecuteTest, AFailingWorkerStopsTheRunWithItsMessage) {
  for (int jobs : {1, 3}) {
    Collected done;
    try {
      ExecuteEpisodes(
          40, {.jobs = jobs}, [](int) { return std::make_unique<FakeWorker>(5); }, done.Sink());
      ADD_FAILURE() << "no error with " << jobs << " workers";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("evaluation worker failed: boom on 5"));
    }
    EXPECT_EQ(done.items.count(5), 0u);
    EXPECT_LT(done.items.size(), 40u);
  }
}

TEST(ExecuteTest, AnInterruptStartsNothingMore) {
  std::atomic<bool> stop{false};
  Collected done;
  ExecuteEpisodes(
      10, {.jobs = 1, .interrupt = &stop}, [](int) { return std::make_unique<FakeWorker>(); },
      [&](std::size_t item, EpisodeRecord record) {
        done.Sink()(item, std::move(record));
        if (item == 2) stop = true;
      });
  EXPECT_EQ(done.items, (std::multiset<std::size_t>{0, 1, 2}));
}

TEST(ExecuteTest, AnInterruptedEpisodeIsNeitherReportedNorFollowed) {
  Collected done;
  ExecuteEpisodes(
      10, {.jobs = 1}, [](int) { return std::make_unique<FakeWorker>(-1, 4); }, done.Sink());
  EXPECT_EQ(done.items, (std::multiset<std::size_t>{0, 1, 2, 3}));
}

TEST(ExecuteTest, AnExecutionKnowsWhatFinished) {
  Execution run;
  run.records.resize(3);
  run.records[0] = EpisodeRecord{"t", 0, {}};
  run.records[2] = EpisodeRecord{"t", 2, {}};
  EXPECT_TRUE(run.partial());
  ASSERT_EQ(run.Finished().size(), 2u);
  EXPECT_EQ(run.Finished()[1].index, 2);
  run.records[1] = EpisodeRecord{"t", 1, {}};
  EXPECT_FALSE(run.partial());
}

}  // namespace
}  // namespace rsim::eval
