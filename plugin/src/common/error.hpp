#pragma once
// Errors inside the core are exceptions carrying a status; the C ABI firewall turns them into
// dc_status + a sentence. Values mirror dc_status (checked by static_assert in api/).
#include <stdexcept>
#include <string>
#include <sstream>

namespace dronecine {

enum class Status : int {
  Ok = 0,
  NullArgument = 1,
  InvalidArgument = 2,
  BadSettings = 3,
  UnknownId = 4,
  Io = 5,
  BadScene = 6,
  NoScene = 7,
  Cancelled = 8,
  Degenerate = 9,
  NotReady = 10,
  BadFormat = 11,
  Capacity = 12,
  Internal = 13,
};

class Error : public std::runtime_error {
 public:
  Error(Status status, const std::string& what) : std::runtime_error(what), status_(status) {}
  Status status() const { return status_; }

 private:
  Status status_;
};

// Builds a message from streamable parts: fail(Status::Io, "cannot open '", path, "'").
template <typename... Parts>
[[noreturn]] void fail(Status status, const Parts&... parts) {
  std::ostringstream os;
  os.precision(17);
  (os << ... << parts);
  throw Error(status, os.str());
}

}  // namespace dronecine
