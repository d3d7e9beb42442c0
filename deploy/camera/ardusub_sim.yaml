# The camera of ardusub_sim (the ArduSub stand-in's rendered stream): exactly the renderer's
# pinhole, vehicle_io's default camera (640 x 480 px, 80 deg horizontal field of view,
# square pixels, centre at (w-1)/2, (h-1)/2: geometry::CameraModel::from_fov), no distortion.
camera: "ardusub_sim rendered camera (640x480, 80 deg hfov)"
width_px: 640
height_px: 480
fx_px: 381.3611496301472
fy_px: 381.3611496301472
cx_px: 319.5
cy_px: 239.5
distortion: [0, 0, 0, 0, 0]
offset_xi_m: 0
offset_eta_m: 0
