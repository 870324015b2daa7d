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
    queue.submit([&order, i] {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      order.push_back(i);
      return ok();
    });
  }
  EXPECT_TRUE(queue.drain().has_value());
  ASSERT_EQ(order.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(order[i], i);
}

TEST(WriterQueue, CollectsTheFirstErrorAndCountsTheRest) {
  WriterQueue queue(1);
  queue.submit([] { return ok(); });
  queue.submit([] { return unexpected("disk full on frame 3"); });
  queue.submit([] { return unexpected("disk full on frame 4"); });
  queue.submit([]() -> Expected<void> { throw std::runtime_error("boom"); });
  const Expected<void> s = queue.drain();
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().message, "disk full on frame 3 (and 2 more failed writes)");
  EXPECT_TRUE(queue.drain().has_value());  // errors are reported once
}

TEST(WriterQueue, SubmitBlocksWhenFull) {
  WriterQueue queue(1);
  std::atomic<bool> release{false};
  std::atomic<int> done{0};
  queue.submit([&] {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++done;
    return ok();
  });
  // Wait for the worker to take the first job, then fill the single waiting slot.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  queue.submit([&] {
    ++done;
    return ok();
  });
  std::atomic<bool> third_submitted{false};
  std::thread producer([&] {
    queue.submit([&] {
      ++done;
      return ok();
    });
    third_submitted = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(third_submitted.load());
  release = true;
  producer.join();
  EXPECT_TRUE(queue.drain().has_value());
  EXPECT_EQ(done.load(), 3);
}

TEST(WriterQueue, DestructorFinishesPendingJobs) {
  std::atomic<int> done{0};
  {
    WriterQueue queue(4);
    for (int i = 0; i < 4; ++i)
      queue.submit([&] {
        ++done;
        return ok();
      });
  }
  EXPECT_EQ(done.load(), 4);
}

}  // namespace
}  // namespace xanim::render
