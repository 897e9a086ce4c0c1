# Jump test: the paper pulse (section 4.2) with the torques scaled down ten times, and the
# squat kept as the desired posture after it: too weak to lift off. Runs to 0.6 s.
name: no-liftoff
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: pulse
  torques: [120, -168, 150, -92]              # N m, pitch link torques, paper pulse / 10
  width: 0.05                                 # s
control:
  gravity_compensation: pinned
  gain_scale_squat: 1.0
  gain_scale_after_squat: 0.5
  velocity_gain_ratio: 0.25
  flight: paper
  desired_after_squat:
    pitch: [-3*pi/8, pi/4, -pi/3, pi/3]     # rad: keep squatting
stop:
  at: end
  time: 0.6                                   # s
integrator:
  method: adams_bdf
  rtol: 3.0e-11
  atol: 3.0e-13
  output_step: 0.001                          # s
