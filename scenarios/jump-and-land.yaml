# A whole jump of the paper's body: the squat, an impulse whose pitch rates take it nearly
# straight up (a CoG take-off velocity of 0.08 m/s forward, 2.71 m/s up), lift-off, flight, the
# landing on the toe with Coulomb friction mu = 0.8 on a rigid, perfectly inelastic ground, and
# standing in the posture of the touchdown until the body is at rest.
name: jump-and-land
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
  restitution: 0.0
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
