// SPDX-License-Identifier: MIT
// A small background writer so image encoding overlaps the rendering of the next frame.
//
// One worker thread runs submitted jobs strictly in submission order (so appending frames to
// one GifWriter from successive jobs is safe). Submit blocks while `capacity` jobs are
// waiting, which bounds the memory held by queued frames. Jobs report failure through their
// Expected<void>; the queue keeps the first error and a count of the others until drain().
//
// Usage: move the Framebuffer into the job's lambda so the render loop can reuse nothing it
// shares with the writer:
//   queue.submit([fb = std::move(frame), path] { return write_exr(path, fb); });
//
// Thread safety: Submit and Drain may be called from any one thread at a time (the render
// loop). A job must not call Submit or Drain on its own queue.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "base/expected.h"

namespace xanim::render {

class WriterQueue {
 public:
  // capacity >= 1: the number of jobs that may wait while one runs.
  explicit WriterQueue(size_t capacity = 2);
  // Runs every submitted job to completion, then stops the worker. Errors not collected by
  // drain() are dropped, so call drain() first to see them.
  ~WriterQueue();
  WriterQueue(const WriterQueue&) = delete;
  WriterQueue& operator=(const WriterQueue&) = delete;

  // Queues `job` (non-empty); blocks while the queue is full. A job that throws counts as a
  // failed job with the exception's message.
  void submit(std::function<Expected<void>()> job);

  // Waits until every submitted job has run. Returns ok, or the first error followed by the
  // number of further failures; then forgets the errors.
  Expected<void> drain();

 private:
  void run();

  const size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<Expected<void>()>> jobs_;
  bool running_job_ = false;
  bool stopping_ = false;
  std::string first_error_;
  size_t further_errors_ = 0;
  std::thread worker_;  // last: starts after the members it uses exist
};

}  // namespace xanim::render
