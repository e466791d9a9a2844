# The held box's weight fed forward to the arms, beside their own (gravity compensation, which
# cfg/recipes/g1_damped_arms.yaml and bimanual_lift.yaml turn on): each hand touching the box while
# it is off the table gets half its weight through its Jacobian (contact_explicit/sim/gravity.py,
# PayloadTorque), as an arm controller that knows its load does. On the authors' soft arm gains
# (kp 14.2 N m/rad) the hands otherwise settle 5.6 cm below where iteration 8746's joint targets
# would put rigid arms while it carries the box (benchmarks/hand_sag.py; docs/results.md,
# fifty-fifth session). Untrained, iteration 8746 reposes no better under it: that sag is a
# near-constant offset the policy already makes up. A controller change, not the paper's: train
# and evaluate with it alike,
#   python train.py --task Humanoid-Bimanual --checkpoint CKPT cfg/recipes/bimanual_lift.yaml \
#       cfg/recipes/palm_friction.yaml cfg/recipes/payload_compensation.yaml
env:
  actions:
    arms:
      params:
        payload: object
