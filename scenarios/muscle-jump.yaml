# A squat jump driven by Hill-type muscles: the paper's body with the seven leg muscles of
# control.musculotendons' preset (saltus::hemami_wyman_2012_musculotendons), held in a 90-degree
# squat by the co-activation feedback through the muscles, then the extensors excited fully:
# the vasti, gluteus maximus and hamstrings at once, the soleus and gastrocnemius 0.1 s later.
# The joints' ranges stop the ankle at 40 degrees, the knee straight and the hip at -15 degrees.
# Near the take-off the ground's force turns from the vertical, and the toe slides its last 2 ms
# on a ground of friction coefficient 0.8.
name: muscle-jump
model: hemami_wyman_2012
squat:
  pitch: [-3*pi/8, 40*pi/180, -50*pi/180, 40*pi/180]   # rad, foot..trunk
  duration: 0.1                                        # s
energise:
  type: excitation
  table:                                               # excitation against s from the energising
    time:            [0, 0.10, 0.15, 1.0]
    vasti:           [1, 1,    1,    1]
    gluteus_maximus: [0, 1,    1,    1]
    hamstrings:      [0, 1,    1,    1]
    soleus:          [0, 0,    1,    1]
    gastrocnemius:   [0, 0,    1,    1]
control:
  musculotendons: hemami_wyman_2012
  joint_limits:                                        # rad
    ankle: {range: [0.6981, 2.6]}                    # 40 degrees up to 149
    knee: {range: [-2.6, 0.0]}                       # straight at most
    hip: {range: [-0.2618, 2.6]}                     # -15 degrees up to 149
friction:
  mu: 0.8
stop:
  at: apex
  time: 1.5
integrator:
  rtol: 1.0e-8
  atol: 1.0e-10
