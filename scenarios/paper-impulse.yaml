# Hemami & Wyman (2012), section 4.1: the four-link body holds a squat for 0.14 s, then an
# impulse sets the pitch rates of the links (Case 2) and the body jumps; run to 0.75 s.
name: paper-impulse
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
  at: end
  time: 0.75                                  # s
integrator:
  method: adams_bdf
  rtol: 3.0e-11
  atol: 3.0e-13
  output_step: 0.001                          # s
