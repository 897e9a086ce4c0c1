# The paper's squat energised by a table of joint torques against time: the hip extends first,
# the knee next and the ankle last (the proximal-to-distal sequence of human squat jumps), each
# torque linear between the rows, within the joint limits of pulse-joint-limits.yaml.
name: pulse-table
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: pulse
  table:                                      # N m against s from the energising
    time:  [0,    0.05, 0.15, 0.25, 0.32, 0.36]
    toes:  [60,   60,   60,   60,   60,   0]
    ankle: [-50,  -100, -150, -250, -250, 0]   # plantar flexion < 0
    knee:  [100,  200,  300,  300,  200,  0]
    hip:   [-150, -300, -300, -250, -150, 0]
control:
  gain_scale_after_squat: 0.5
  flight: internal
  joint_limits:                               # N m and rad/s; knee range in rad
    ankle: {max_torque: 60, max_torque_negative: 250, max_velocity: 20}
    knee: {max_torque: 300, max_torque_negative: 150, max_velocity: 16, range: [-2.6, 0.0]}
    hip: {max_torque: 200, max_torque_negative: 300, max_velocity: 14}
stop:
  at: apex
  time: 1.5
