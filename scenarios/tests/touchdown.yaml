# Jump test: an impulse after which the body lifts off, flies and comes down: the toe reaches
# the ground at about t = 0.663 s, where the run stops (stop.at: touchdown, status "touchdown").
name: touchdown
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: impulse
  pitch_rates: [2.0, 2.0, 6.0, -2.70]        # rad/s after the impulse
control:
  gravity_compensation: pinned
  gain_scale_squat: 1.0
  gain_scale_after_squat: 0.5
  velocity_gain_ratio: 0.25
  flight: paper
stop:
  at: touchdown
  time: 0.75                                  # s
integrator:
  method: adams_bdf
  rtol: 3.0e-11
  atol: 3.0e-13
  output_step: 0.001                          # s
