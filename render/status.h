// SPDX-License-Identifier: MIT
// Error reporting for the render library.
//
// Every operation that can fail because of its input (meshes, transforms, settings, files)
// returns either a `Status` or a `Result<T>`. Both carry a human-readable message that names
// the offending element ("mesh: triangle 12 index 7 out of range (8 vertices)"). Broken
// programmer contracts (e.g. calling `value()` on an error) are asserts, not statuses.
// Nothing in this library throws across its public API or calls exit().
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace xanim::render {

// The success-or-message result of an operation without a value. Cheap to copy when ok.
class [[nodiscard]] Status {
 public:
  // A default-constructed Status is success.
  Status() = default;

  static Status Ok() { return Status(); }
  // `message` must be non-empty; it is what the caller shows the user.
  static Status Error(std::string message) {
    assert(!message.empty() && "an error status needs a message");
    Status s;
    s.message_ = std::move(message);
    s.failed_ = true;
    return s;
  }

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  // Empty when ok().
  const std::string& message() const { return message_; }

  // Returns a copy whose message is "`context`: <message>"; success stays success.
  Status WithContext(const std::string& context) const {
    if (ok()) return *this;
    return Error(context + ": " + message_);
  }

 private:
  std::string message_;
  bool failed_ = false;
};

// Either a T or an error Status (an `expected<T, Status>` for C++20).
template <typename T>
class [[nodiscard]] Result {
 public:
  // Implicit from a value or from an error status so functions can `return value;` or
  // `return Status::Error(...);`. Constructing from an ok Status is a contract violation.
  Result(T value) : value_(std::move(value)) {}       // NOLINT(google-explicit-constructor)
  Result(Status error) : status_(std::move(error)) {  // NOLINT(google-explicit-constructor)
    assert(!status_.ok() && "Result<T> built from an ok Status has no value");
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  // The error; success (empty message) when ok().
  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }

  // Access to the value; calling these on an error is a contract violation.
  T& value() & {
    assert(ok());
    return *value_;
  }
  const T& value() const& {
    assert(ok());
    return *value_;
  }
  T&& value() && {
    assert(ok());
    return std::move(*value_);
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace xanim::render
