#pragma once

#include <stdexcept>
#include <string>

namespace conav::session {

/// Why a request failed, in the terms the API promises (proto/conav/v1/conav.proto); the
/// service maps each to its gRPC status code. The session layer knows nothing of gRPC.
enum class ErrorCode {
  kInvalidArgument,
  kNotFound,
  kUnauthenticated,
  kPermissionDenied,
  kFailedPrecondition,
  kResourceExhausted,
  kUnavailable,
};

/// A failed request: its code and a message that says what to fix.
class ServiceError : public std::runtime_error {
 public:
  ServiceError(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }
  /// When asking again may succeed (s from now): a lease held by another replica runs out
  /// then. < 0: nobody knows.
  double retry_after_s() const { return retry_after_s_; }
  ServiceError& retry_after(double s) {
    retry_after_s_ = s;
    return *this;
  }

 private:
  ErrorCode code_;
  double retry_after_s_ = -1.0;
};

}  // namespace conav::session
