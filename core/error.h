// The one error type of every module: `Status` (ok, or what failed) and `Result<T>` (a value, or
// what failed) for a call that reports its failure to its caller; `ConfigError` (core/config.h)
// for bad input at load time, thrown and reported to the user with its file, line and key.
//
// A failure's text names what failed and why, e.g. "cannot open file: not found" or "non-finite
// rotor thrust"; the caller adds the file or module it called for. Hot paths (the kernel step)
// return Status and never throw.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace ofn::core {

/// What failed, to be returned as a failed Status or Result<T>: `return core::failure("...")`.
struct Failure {
  std::string what;
};
inline Failure failure(std::string what) {
  return Failure{std::move(what)};
}

/// The outcome of a call without a value: ok, or `what` failed.
struct [[nodiscard]] Status {
  bool ok = true;
  std::string what;  ///< empty when ok

  Status() = default;
  Status(Failure f) : ok(false), what(std::move(f.what)) {}  // NOLINT: implicit by design
  static Status good() { return {}; }
  static Status fail(std::string w) { return Failure{std::move(w)}; }
  explicit operator bool() const { return ok; }
};

/// A value of type T, or what failed. Converts implicitly from a T and from a Failure.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}    // NOLINT: implicit by design
  Result(Failure f) : what_(std::move(f.what)) {}  // NOLINT: implicit by design

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// Empty when ok.
  const std::string& error() const { return what_; }
  /// The failure as a Status (ok when there is a value).
  Status status() const { return ok() ? Status{} : Status::fail(what_); }

  /// The value; only when ok().
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T& operator*() & { return *value_; }
  const T& operator*() const& { return *value_; }
  T&& operator*() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

 private:
  std::optional<T> value_;
  std::string what_;
};

}  // namespace ofn::core
