// How every module reports a failure.
//
// - A call that reports its failure to its caller returns `Status` (ok, or what failed) or
//   `Result<T>` (a value, or what failed). Hot paths (the kernel step) use these and never
//   throw. The text names what failed and why ("cannot open file: not found", "non-finite rotor
//   thrust"); the caller adds the file or module it called for.
// - Bad input throws `ConfigError` (core/config.h): the file, line and column, the key and what
//   was expected. Parameters given in code are checked the same way, with `in_code("XxxParams")`
//   as the origin.
// - The environment's failures throw their own kinds, each naming the file or program:
//   `OutputError` (core/atomic_file.h: an output that cannot be written), `SpawnError`
//   (core/process.h: a program that cannot be started), `Interrupted` (core/interrupt.h: a
//   signal), and scenes' `MeshReadError` (a mesh the importer could not read). All derive from
//   std::runtime_error, so a top level catches them as one.
// - A broken precondition of the code itself (a bug, not an input) is std::logic_error.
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
  Status status() const { return ok() ? Status{} : core::failure(what_); }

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
