# Hemami & Wyman (2012), section 4.2: the same squat as section 4.1, but the jump is energised
# by constant pitch link torques held for 50 ms instead of an impulse; run to 0.75 s.
name: paper-pulse
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: pulse
  torques: [1200, -1680, 1500, -920]          # N m, pitch link torques, foot..trunk
  width: 0.05                                 # s
control:
  gravity_compensation: pinned
  gain_scale_squat: 1.0
  gain_scale_after_squat: 0.5
  velocity_gain_ratio: 0.25
  flight: paper
stop:
  at: end
  time: 0.75                                  # s
integrator:
  method: adams_bdf
  rtol: 3.0e-11
  atol: 3.0e-13
  output_step: 0.001                          # s
