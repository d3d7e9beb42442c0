// The camera's calibration for camera_source: a small YAML file (format in
// services/camera_source/README.md, default deploy/camera/bluerov2_lowlight.yaml) with the
// pinhole intrinsics at one resolution, OpenCV's plumb-bob distortion and where the optical
// centre sits on the vehicle. Pure: parsing from text, validation, rescaling to the size a
// stream actually delivers. No I/O, no clock.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "common/geometry/camera.hpp"

namespace cohelm::camera_source {

struct Calibration {
  std::string name;                    ///< what camera this is (free text)
  geometry::CameraModel model{};       ///< intrinsics at model.width_px x height_px, offsets on the vehicle
  std::array<double, 5> distortion{};  ///< k1 k2 p1 p2 k3 (OpenCV); all 0: an ideal pinhole

  bool has_distortion() const;
};

/// Parses and validates a calibration file's text. Throws std::invalid_argument with
/// "<source>: <key>: <problem>" for a missing or bad key, an unknown key, or values out of
/// range (sizes 16..8192 px, focal lengths > 0 and < 100 x the width, principal point inside
/// the image, |distortion| < 10, offsets within +-2 m).
Calibration parse_calibration(const std::string& yaml_text, const std::string& source);

/// The calibration for frames of width x height: as is at its own size; scaled (fx, cx by
/// the width ratio, fy, cy by the height ratio) when the aspect ratio agrees within 1 %
/// (the encoder scaled the sensor image); nullopt when it does not (a crop or another
/// camera: the intrinsics would be wrong, so no frame is published).
std::optional<Calibration> for_frame_size(const Calibration& c, int width_px, int height_px);

}  // namespace cohelm::camera_source
