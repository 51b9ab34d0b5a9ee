# The research platform (research-0.55m.yaml) with twice its odometry noise: the suite runs it to
# show the maps hold where the wheels slip more (docs/SUITE.md). Metres; degrees where a key says _deg.
name: "research-0.55m-2x-odometry"
footprint_radius_m: 0.275
height_m: 1.05
step_height_m: 0.06
body_boxes_m:
  - [-0.19, -0.19, 0.05, 0.19, 0.19, 0.40]   # the base
  - [-0.20, -0.04, 0.40, -0.10, 0.04, 0.72]  # the mast under the scanner
scanner:
  position_m: [-0.15, 0.0, 0.85]
  rpy_deg: [0, 0, 0]
camera:
  position_m: [0.12, 0.04, 0.02]
  rpy_deg: [0, 0, 0]
  size_px: [640, 480]
  focal_px: [500, 500]
  centre_px: [319.5, 239.5]
base:
  max_speed_mps: 1.0
  max_turn_rate_deg_s: 90
odometry:
  distance_sigma_per_m: 0.04
  heading_sigma_deg_per_m: 2.0
  turn_sigma_per_rad: 0.02
image_time_s: 10
