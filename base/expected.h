// SPDX-License-Identifier: MIT
//
// The project's one vocabulary for failures caused by input (a file, a scene, a flag, an image,
// a mesh): `Error` says what is wrong and where, `Expected<T>` holds either a T or an Error.
// Broken programmer contracts (reading value() of an error, error() of a value) are asserts,
// never Errors. Shaped like C++23's std::expected so that it can be replaced by it once every
// compiler we build with has it (clang-14 with libstdc++ 12, the libFuzzer build, does not).
//
// Header-only and dependency-free: anim/, render/ and everything above them include it.
#pragma once

#include <cassert>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace xanim {

// Where in an input file something is. `file` empty: no file (a flag, an in-memory buffer, an
// API call). `line` and `column` count from 1; 0 means unknown.
struct FileLocation {
  std::string file;
  long line = 0;
  long column = 0;

  bool empty() const { return file.empty() && line == 0; }
  friend bool operator==(const FileLocation&, const FileLocation&) = default;
};

// What caused a failure, for the few callers that act on the cause rather than just show the
// message (the CLI maps it to its exit codes in app/; nothing below app/ knows those codes).
// Classified by cause, not by consumer:
enum class ErrorKind {
  input,      // bad input: a file, a scene, an image, a mesh, an argument value (the default)
  usage,      // a request that contradicts itself or the program's limits (a flag, a job spec)
  output,     // a result could not be written (a folder, a file, a full disk)
  runtime,    // the work itself failed on good input (a frame that could not be rendered)
  cancelled,  // stopped on request (an interrupt) before it finished
  external,   // another system refused the request or could not be asked (a batch system's sbatch)
};

// "input", "usage", "output", "runtime", "cancelled", "external".
constexpr const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::input:
      return "input";
    case ErrorKind::usage:
      return "usage";
    case ErrorKind::output:
      return "output";
    case ErrorKind::runtime:
      return "runtime";
    case ErrorKind::cancelled:
      return "cancelled";
    case ErrorKind::external:
      return "external";
  }
  return "?";
}

// Bad external input: a message a user can act on and, where known, the place it refers to.
// `message` never repeats the location; to_string() puts them together as compilers do
// ("scene.json:3:14: timeline.fps must be > 0"). `kind` is not part of the text.
struct Error {
  std::string message;
  FileLocation where;
  ErrorKind kind = ErrorKind::input;

  Error() = default;
  Error(std::string message_text) : message(std::move(message_text)) {}  // NOLINT: implicit
  Error(std::string message_text, FileLocation location)
      : message(std::move(message_text)), where(std::move(location)) {}
  Error(std::string message_text, ErrorKind error_kind)
      : message(std::move(message_text)), kind(error_kind) {}
  Error(std::string message_text, FileLocation location, ErrorKind error_kind)
      : message(std::move(message_text)), where(std::move(location)), kind(error_kind) {}

  // Returns this error with "`context`: " put before the message (the location and the kind
  // are kept), for callers that add what they were doing ("frame 12: ...").
  Error with_context(const std::string& context) const& {
    return Error(context + ": " + message, where, kind);
  }
  Error with_context(const std::string& context) && {
    message = context + ": " + message;
    return std::move(*this);
  }

  friend bool operator==(const Error&, const Error&) = default;
};

// "file:line:column: message", "file:line: message", "file: message" or "message".
inline std::string to_string(const Error& e) {
  std::string out;
  if (!e.where.file.empty()) out = e.where.file;
  if (e.where.line > 0) {
    if (!out.empty()) out += ':';
    out += std::to_string(e.where.line);
    if (e.where.column > 0) out += ':' + std::to_string(e.where.column);
  }
  if (!out.empty()) out += ": ";
  return out + e.message;
}

// The error side of an Expected, as std::unexpected.
class Unexpected {
 public:
  explicit Unexpected(Error e) : error_(std::move(e)) {}
  const Error& error() const& { return error_; }
  Error&& error() && { return std::move(error_); }

 private:
  Error error_;
};

// unexpected("message") / unexpected(Error{...}): builds the error side of any Expected<T>.
inline Unexpected unexpected(Error e) { return Unexpected(std::move(e)); }
inline Unexpected unexpected(std::string message) { return Unexpected(Error(std::move(message))); }
inline Unexpected unexpected(const char* message) { return Unexpected(Error(message)); }
inline Unexpected unexpected(std::string message, FileLocation where) {
  return Unexpected(Error(std::move(message), std::move(where)));
}
inline Unexpected unexpected(std::string message, ErrorKind kind) {
  return Unexpected(Error(std::move(message), kind));
}

// Either a T or an Error. `Expected<void>` is "nothing, or an error"; default-constructed it is
// success.
template <class T>
class [[nodiscard]] Expected {
 public:
  using value_type = T;  // NOLINT(readability-identifier-naming): std::expected's name

  Expected()
    requires std::is_default_constructible_v<T>
      : v_(std::in_place_index<0>) {}
  Expected(const T& value) : v_(std::in_place_index<0>, value) {}         // NOLINT: implicit
  Expected(T&& value) : v_(std::in_place_index<0>, std::move(value)) {}   // NOLINT: implicit
  template <class U>
    requires(std::is_constructible_v<T, U &&> && !std::is_same_v<std::decay_t<U>, T> &&
             !std::is_same_v<std::decay_t<U>, Expected> &&
             !std::is_same_v<std::decay_t<U>, Unexpected>)
  Expected(U&& value) : v_(std::in_place_index<0>, std::forward<U>(value)) {}  // NOLINT: implicit
  Expected(Unexpected u) : v_(std::in_place_index<1>, std::move(u).error()) {}  // NOLINT

  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & {
    assert(has_value() && "value() of an Expected holding an error");
    return std::get<0>(v_);
  }
  const T& value() const& {
    assert(has_value() && "value() of an Expected holding an error");
    return std::get<0>(v_);
  }
  T&& value() && {
    assert(has_value() && "value() of an Expected holding an error");
    return std::get<0>(std::move(v_));
  }
  template <class U>
  T value_or(U&& fallback) const& {
    return has_value() ? std::get<0>(v_) : static_cast<T>(std::forward<U>(fallback));
  }

  const Error& error() const& {
    assert(!has_value() && "error() of an Expected holding a value");
    return std::get<1>(v_);
  }
  Error&& error() && {
    assert(!has_value() && "error() of an Expected holding a value");
    return std::get<1>(std::move(v_));
  }

  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Error> v_;
};

template <>
class [[nodiscard]] Expected<void> {
 public:
  using value_type = void;  // NOLINT(readability-identifier-naming): as std::expected

  Expected() = default;
  Expected(Unexpected u) : error_(std::move(u).error()), failed_(true) {}  // NOLINT: implicit

  bool has_value() const { return !failed_; }
  explicit operator bool() const { return has_value(); }
  void value() const { assert(has_value() && "value() of an Expected holding an error"); }

  const Error& error() const& {
    assert(!has_value() && "error() of an Expected holding a value");
    return error_;
  }
  Error&& error() && {
    assert(!has_value() && "error() of an Expected holding a value");
    return std::move(error_);
  }

 private:
  Error error_;
  bool failed_ = false;
};

// Success of an Expected<void>, for `return ok();` beside `return unexpected(...)`.
inline Expected<void> ok() { return {}; }

}  // namespace xanim
