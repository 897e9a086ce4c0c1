# scenarios/jump-and-land.yaml on compliant ground: the feet's points pushed by a Hunt-Crossley
# ground (1000 N at 1 cm depth per point) with Coulomb friction mu = 0.8 regularised below
# 0.01 m/s, and no contact events: the body sinks into it in the squat, pushes off, flies, lands
# without an impact impulse and stands.
name: jump-and-land-compliant
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3]       # rad, foot..trunk
  duration: 0.14                              # s
energise:
  type: impulse
  pitch_rates: [2.0, -2.0, 4.0, -2.70]       # rad/s after the impulse
control:
  gravity_compensation: pinned
  gain_scale_squat: 1.0
  gain_scale_after_squat: 0.5
  velocity_gain_ratio: 0.25
  flight: paper
friction:
  mu: 0.8
ground:
  model: compliant
  stiffness: 1.0e6                            # N/m^1.5: F_z = k d^n (1 + 3/2 c dd)
  exponent: 1.5
  dissipation: 2.0                            # s/m
  transition_speed: 0.01                      # m/s
landing:                                      # holds the posture of the touchdown
  gain_scale: 1.0
  rest_speed: 0.01                            # m/s and rad/s
  rest_time: 0.1                              # s
stop:
  at: rest
  time: 4.0                                   # s
integrator:
  method: adams_bdf
  rtol: 3.0e-11
  atol: 3.0e-13
  output_step: 0.001                          # s
