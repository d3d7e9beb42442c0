// Frame conventions shared by the simulator, vision and control. Read this first.
//
// World frame W (a top-down map of the surface): x to the right of the map, y up the
// map, z up out of the water. Angles are counter-clockwise seen from above, in rad.
//
// Body frame B of the vehicle: xi forward, eta to the vehicle's LEFT, z up. The pose
// q = [x, y, theta] maps B to W (paper eq. 1): p_W = p + R(theta) p_B.
//
// Path: a directed curve with arc length s. Its heading theta_r(s) is the tangent in
// the direction of increasing s; its curvature rho = d theta_r / ds is POSITIVE where
// the path turns LEFT (counter-clockwise) as it is travelled.
//
// Errors of the vehicle to the reference point q_r = [x_r, y_r, theta_r] on the path
// (paper eq. 3): [e1, e2]^T = R(theta)^T ([x_r, y_r] - [x, y]), e3 = wrap(theta_r - theta).
//   e2 > 0: the path passes to the vehicle's LEFT.
//   e3 > 0: the path heads counter-clockwise of the vehicle (turn left to align).
// The reference robot of the paper is placed so that e1 = 0 (eq. 9 holds e1 = de1/dt = 0):
// it is where the vehicle's LATERAL axis (the eta line through the vehicle's reference
// point) crosses the path, NOT the closest point. There e2 = d / cos(e3) for a path at
// perpendicular distance d. path_error() returns that point (path.hpp), and vision
// measures the same one: where the tape crosses the image row through the reference point.
//
// Camera C: looks UP at the surface plane from the vehicle, optical axis +z. Image
// top is the vehicle's forward direction. Pixel u grows to the image right, v down.
// Because the camera looks up, image right is the vehicle's LEFT (+eta) and image
// down is the vehicle's backward direction (-xi):
//   u = cx + fx * eta / h,   v = cy - fy * xi / h,   h = distance camera -> surface.
// An image shown on screen is therefore the top-down map MIRRORED.
#pragma once

namespace cohelm::geometry {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace cohelm::geometry
