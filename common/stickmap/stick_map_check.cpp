#include "common/stickmap/stick_map_check.hpp"

#include <array>
#include <charconv>
#include <utility>

namespace cohelm::stickmap {

namespace {

std::string shortest(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

}  // namespace

std::optional<StickMapDifference> first_difference(const StickShape& control, const StickShape& console) {
  const std::array<std::pair<std::string_view, double StickShape::*>, 4> fields{{
      {kKeyOmegaMax, &StickShape::omega_max_rad_s},
      {kKeyPhiMax, &StickShape::phi_max_rad},
      {kKeyDeadband, &StickShape::phi_deadband_rad},
      {kKeyRounding, &StickShape::rounding},
  }};
  for (const auto& [key, field] : fields) {
    const double a = control.*field;
    const double b = console.*field;
    if (!(a == b)) return StickMapDifference{key, a, b};  // NaN != anything
  }
  return std::nullopt;
}

std::string describe(const StickMapDifference& d) {
  return "stick map differs from control's: " + std::string(d.key) + " control " + shortest(d.control) +
         " console " + shortest(d.console);
}

}  // namespace cohelm::stickmap
