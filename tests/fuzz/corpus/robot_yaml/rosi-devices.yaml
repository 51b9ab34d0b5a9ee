name: "rosi"
rosi:
  lms:
    port: /dev/ttyUSB0
    baud: 500000
    resolution_deg: 1
    reflectivity: true
  unit:
    port: /dev/ttyUSB1
    kind: index
  beta_step_deg: 1
  calibration_file: no-such-mount.yaml
