# An arm swing on the paper's body with arms (hemami_wyman_2012_arms): the legs and trunk are
# energised by a 50 ms pulse of constant joint torques (pairs toes, ankle, knee, hip; the pulse
# that lifts the four-body body off, tests/jump/jump_test_util.hpp), and the shoulders swing the
# arms with a pulse of their own over the same 50 ms: 120 N m for both arms, positive, which
# turns them about the shoulder from along the forward-leaning trunk (the hands behind the hips)
# backward and up, so that their CoG rises. examples/arm_swing runs it beside the same jump with
# the arms held (the shoulder and elbow entries zero).
name: arm-swing
model: hemami_wyman_2012_arms
energise:
  type: pulse
  joint_torques: [2000, 500, 1200, -800, 120, 0]    # N m: toes, ankle, knee, hip, shoulder, elbow
  width: 0.05                                       # s
stop:
  at: apex
  time: 1.0                                         # s
