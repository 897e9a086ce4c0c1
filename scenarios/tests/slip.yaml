# Jump test: the paper impulse (section 4.1) with Coulomb friction mu = 0.3 at the toe,
# low enough that the toe should slip; the run stops there (stop.at: slip).
name: slip
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: impulse
  pitch_rates: [2.70, -2.70, 3.6, -2.70]      # rad/s after the impulse
control:
  gravity_compensation: pinned
  gain_scale_squat: 1.0
  gain_scale_after_squat: 0.5
  velocity_gain_ratio: 0.25
  flight: paper
stop:
  at: slip
  time: 0.75                                  # s
integrator:
  method: adams_bdf
  rtol: 3.0e-11
  atol: 3.0e-13
  output_step: 0.001                          # s
friction:
  mu: 0.3
