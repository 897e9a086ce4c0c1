# A body given in full (model: custom): the paper's foot, leg and thigh, a trunk that leaves a
# head and both arms (lumped, as the paper lumps both legs) to bodies of their own, the head and
# the arms on the trunk: a tree with a branch at the trunk. The squat is the paper's with the
# head upright on the trunk and the arms hanging along it; the impulse sets the pitch rates as
# in section 4.1, the head and the arms moving with the trunk.
name: custom-tree
model: custom
bodies:                                       # root first; kg, kg m^2, m in the body frame
  - {name: foot, mass: 2, inertia: [0.0193, 0.0154, 0.0047], r: [0, 0, -0.15], s: [0, 0, 0.15],
     points: {toe: [0, 0, -0.15], heel: [0.03, 0, 0.12]}}
  - {name: leg, joint: ankle, mass: 6, inertia: [0.2411, 0.21, 0.40], r: [0, 0, -0.27],
     s: [0, 0, 0.24]}
  - {name: thigh, joint: knee, mass: 16, inertia: [0.2963, 0.18, 0.1735], r: [0, 0, -0.25],
     s: [0, 0, 0.20]}
  - {name: trunk, joint: hip, mass: 35, inertia: [0.9, 0.75, 0.4], r: [0, 0, -0.24],
     s: [0, 0, 0.24]}
  # on the trunk's s (the neck), its own r below its CoG
  - {name: head, parent: trunk, joint: neck, mass: 4.5, inertia: [0.025, 0.025, 0.018],
     r: [0, 0, -0.11], s: [0, 0, 0.11], points: {crown: [0, 0, 0.11]}}
  # on the shoulders, 0.05 m below the neck; hanging, its joint above its CoG
  - {name: arms, parent: trunk, at: [0, 0, 0.19], joint: shoulders, mass: 6.5,
     inertia: [0.17, 0.17, 0.01], r: [0, 0, 0.3], s: [0, 0, -0.35], points: {hands: [0, 0, -0.35]}}
squat:
  pitch: [-3*pi/8, pi/4, -pi/3, pi/3, pi/3, pi/3]   # rad, in body order
  duration: 0.14                                    # s
energise:
  type: impulse
  pitch_rates: [2.70, -2.70, 3.6, -2.70, -2.70, -2.70]   # rad/s after the impulse
stop:
  at: end
  time: 0.75                                        # s
