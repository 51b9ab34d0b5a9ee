name: "devices"
base:
  max_speed_mps: 0.5
rosi:
  lms:
    port: /dev/ttyUSB0
  unit:
    port: /dev/ttyUSB1
base_device:
  port: /dev/ttyUSB2
  baud: 57600
  answer_margin_s: 3
