// SPDX-License-Identifier: MIT
#include "render/writer_queue.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

TEST(WriterQueue, RunsJobsInOrderAndDrainWaitsForThem) {
  WriterQueue queue(2);
  std::vector<int> order;  // only touched by the worker until Drain returns
  for (int i = 0; i < 20; ++i) {
    queue.Submit([&order, i] {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      order.push_back(i);
      return Status::Ok();
    });
  }
  EXPECT_TRUE(queue.Drain().ok());
  ASSERT_EQ(order.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(order[i], i);
}

TEST(WriterQueue, CollectsTheFirstErrorAndCountsTheRest) {
  WriterQueue queue(1);
  queue.Submit([] { return Status::Ok(); });
  queue.Submit([] { return Status::Error("disk full on frame 3"); });
  queue.Submit([] { return Status::Error("disk full on frame 4"); });
  queue.Submit([]() -> Status { throw std::runtime_error("boom"); });
  const Status s = queue.Drain();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "disk full on frame 3 (and 2 more failed writes)");
  EXPECT_TRUE(queue.Drain().ok());  // errors are reported once
}

TEST(WriterQueue, SubmitBlocksWhenFull) {
  WriterQueue queue(1);
  std::atomic<bool> release{false};
  std::atomic<int> done{0};
  queue.Submit([&] {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++done;
    return Status::Ok();
  });
  // Wait for the worker to take the first job, then fill the single waiting slot.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  queue.Submit([&] {
    ++done;
    return Status::Ok();
  });
  std::atomic<bool> third_submitted{false};
  std::thread producer([&] {
    queue.Submit([&] {
      ++done;
      return Status::Ok();
    });
    third_submitted = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(third_submitted.load());
  release = true;
  producer.join();
  EXPECT_TRUE(queue.Drain().ok());
  EXPECT_EQ(done.load(), 3);
}

TEST(WriterQueue, DestructorFinishesPendingJobs) {
  std::atomic<int> done{0};
  {
    WriterQueue queue(4);
    for (int i = 0; i < 4; ++i)
      queue.Submit([&] {
        ++done;
        return Status::Ok();
      });
  }
  EXPECT_EQ(done.load(), 4);
}

}  // namespace
}  // namespace xanim::render
