# The paper's platform as this project modelled it (an example; the default robot is research-0.55m.yaml): 0.8 m across,
# the RoSi scanner 0.85 m above the floor. Metres; degrees where a key says _deg. See docs/ROBOT.md.
name: "rosete-0.8m"
footprint_radius_m: 0.40        # the circle about the robot origin that holds the base
height_m: 1.05                  # scanner included: higher points are high obstacles
step_height_m: 0.06             # lower points are floor (what the base rolls over)
body_boxes_m:                   # what the scanner sees of the robot: [x0, y0, z0, x1, y1, z1]
  - [-0.30, -0.25, 0.05, 0.30, 0.25, 0.45]   # the base
  - [-0.20, -0.04, 0.45, -0.10, 0.04, 0.72]  # the mast under the scanner
scanner:                        # the RoSi's centre in the robot frame (x forward, y left, z up)
  position_m: [-0.15, 0.0, 0.85]
  rpy_deg: [0, 0, 0]            # turned from looking forward along x with its axis
camera:                         # in the scanner frame (x up, y right, z forward)
  position_m: [0.12, 0.04, 0.02]
  rpy_deg: [0, 0, 0]            # turned from looking along the scanner's axis
  size_px: [640, 480]
  focal_px: [500, 500]
  centre_px: [319.5, 239.5]
base:
  max_speed_mps: 1.5
  max_turn_rate_deg_s: 57.2957795  # 1 rad/s
odometry:                       # 1 sigma
  distance_sigma_per_m: 0.02
  heading_sigma_deg_per_m: 1.0
  turn_sigma_per_rad: 0.01
image_time_s: 10                # one depth image
