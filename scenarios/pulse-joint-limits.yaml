# The paper's squat energised by joint torques of a human's size, each joint limited in torque by
# its angle-independent maximum falling with its speed (Hill's hyperbola), and the knee in range:
# a squat jump of about 0.3 m with a peak ground force of 2 body weights.
name: pulse-joint-limits
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: pulse
  joint_torques: [60, -200, 300, -300]        # N m: toes, ankle (plantar flexion < 0), knee, hip
  width: 0.4                                  # s
  rise: 0.05                                  # s
  fall: 0.02                                  # s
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
