#include "common/dds/error.hpp"

namespace cohelm::dds {

DdsError::DdsError(const std::string& what, dds_return_t rc) : std::runtime_error(what), rc_(rc) {}

std::string describe_rc(const char* what, dds_return_t rc) {
  return std::string(what) + ": " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")";
}

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(describe_rc(what, rc), rc);
  return rc;
}

}  // namespace cohelm::dds
