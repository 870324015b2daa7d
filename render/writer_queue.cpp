// SPDX-License-Identifier: MIT
#include "render/writer_queue.h"

#include <cassert>
#include <exception>
#include <utility>

namespace xanim::render {

WriterQueue::WriterQueue(size_t capacity) : capacity_(capacity), worker_([this] { run(); }) {
  assert(capacity >= 1);
}

WriterQueue::~WriterQueue() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void WriterQueue::submit(std::function<Expected<void>()> job) {
  assert(job);
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return jobs_.size() < capacity_; });
  jobs_.push_back(std::move(job));
  lock.unlock();
  changed_.notify_all();
}

Expected<void> WriterQueue::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return jobs_.empty() && !running_job_; });
  if (first_error_.empty()) return ok();
  std::string message = std::move(first_error_);
  if (further_errors_ > 0) {
    message += " (and " + std::to_string(further_errors_) + " more failed writes)";
  }
  first_error_.clear();
  further_errors_ = 0;
  return unexpected(std::move(message));
}

void WriterQueue::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping, and everything submitted has run
    std::function<Expected<void>()> job = std::move(jobs_.front());
    jobs_.pop_front();
    running_job_ = true;
    lock.unlock();
    changed_.notify_all();  // a slot is free for Submit
    Expected<void> result;
    try {
      result = job();
    } catch (const std::exception& e) {
      result = unexpected(std::string("write job threw: ") + e.what());
    } catch (...) {
      result = unexpected("write job threw an unknown exception");
    }
    job = nullptr;  // free the job's frame before taking the lock
    lock.lock();
    running_job_ = false;
    if (!result.has_value()) {
      if (first_error_.empty()) {
        first_error_ = result.error().message;
      } else {
        ++further_errors_;
      }
    }
    changed_.notify_all();
  }
}

}  // namespace xanim::render
