# Default calibration of camera_source: the BlueROV2's Low-Light HD USB camera as BlueOS
# streams it (H.264, 1920 x 1080). NOMINAL, not measured: fx from the 80 deg horizontal field
# of view under water that Blue Robotics states for the camera behind the flat dome port,
# square pixels, principal point at the centre, no distortion. Calibrate your own camera
# (e.g. OpenCV's chessboard calibration, under water) and point camera.calibration at the
# result: format in services/camera_source/README.md. A stream of another size with the same
# aspect ratio (1280x720, 640x360) is served by scaling these numbers.
camera: "BlueROV2 Low-Light HD USB camera, nominal (80 deg hfov in water)"
width_px: 1920
height_px: 1080
fx_px: 1144.0834488904418
fy_px: 1144.0834488904418
cx_px: 959.5
cy_px: 539.5
distortion: [0, 0, 0, 0, 0]
offset_xi_m: 0
offset_eta_m: 0
