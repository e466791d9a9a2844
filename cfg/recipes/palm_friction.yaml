# The bimanual object's torsional friction as a hand's contact patch gives it, instead of MuJoCo's
# default 0.005 m. The sphere hands touch the object at one point each, and about the line through
# the two points nothing but torsional friction resists a turn: at 0.005 m a box held pitched about
# that line swings back to hanging level whatever the policy does, which leaves 0.29 rad of the
# repose targets' rotation out of reach (benchmarks/grip_pitch.py; docs/results.md, forty-eighth
# section). A contact patch of radius a pressed uniformly resists a spin with up to (2/3) mu a
# times the normal force: 0.02 m is a patch of 1.5 cm under the box's sliding friction of 2, as a
# rubber hand pressed with about 9 N makes. The object's friction is the one that acts in the hands
# (contact priorities, contact_explicit/sim/scene.py) and the table's under the object, so only the
# hand-object contacts change. Trained with it (docs/results.md, fifty-fourth session):
#   python train.py --task Humanoid-Bimanual --checkpoint CKPT cfg/recipes/bimanual_lift.yaml cfg/recipes/palm_friction.yaml
#   python play.py --task Humanoid-Bimanual --checkpoint checkpoints/Humanoid-Bimanual-palm-fixed-gpu-it8746.pt --as_trained
env:
  scene:
    objects:
      object: {friction: [2.0, 0.02, 0.0001]}
