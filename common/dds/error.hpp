// Return-code handling for the Cyclone DDS C API: every negative dds_return_t goes
// through check(), which names the call and uses dds_strretcode. Throwing is for set-up;
// loops use the non-throwing ok() and count failures.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace cohelm::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  dds_return_t code() const { return rc_; }

 private:
  dds_return_t rc_;
};

/// "what: <dds_strretcode(rc)> (rc)".
std::string describe_rc(const char* what, dds_return_t rc);

/// Returns rc when it is not negative; throws DdsError naming `what` otherwise.
dds_return_t check(dds_return_t rc, const char* what);

/// True when rc is not negative; never throws.
inline bool ok(dds_return_t rc) { return rc >= 0; }

}  // namespace cohelm::dds
