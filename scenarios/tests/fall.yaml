# Jump test: no energising, no gravity compensation and weak gains after the squat: the body
# should collapse (status "fall"). Runs to 2 s.
name: fall
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: none
control:
  gravity_compensation: none
  gain_scale_squat: 1.0
  gain_scale_after_squat: 0.05
  velocity_gain_ratio: 0.25
  flight: paper
fall:
  com_below: 0.6                              # m: reached before a point of the folding body reaches the ground
stop:
  at: end
  time: 2.0                                   # s
integrator:
  method: adams_bdf
  rtol: 3.0e-11
  atol: 3.0e-13
  output_step: 0.001                          # s
