# The arms the lifting bimanual policies were trained on (checkpoints/Humanoid-Bimanual-pmask-it1683.pt,
# Humanoid-Bimanual-bonus-it3534.pt, Humanoid-Bimanual-crot-it4219.pt, Humanoid-Bimanual-crot1-it5742.pt,
# and the distilled Humanoid-Bimanual-distill-*.pt): critically damped (cfg/robots/g1_arms_damped.yaml) and with
# gravity compensation, so that a held box swings less under the policy's action noise
# (docs/results.md, thirty-seventh and thirty-eighth sessions). Play and evaluate those checkpoints
# with it, as a trailing argument:
#   python play.py --task Humanoid-Bimanual --checkpoint checkpoints/Humanoid-Bimanual-bonus-it3534.pt \
#       cfg/recipes/g1_damped_arms.yaml
env:
  scene:
    robot: g1_arms_damped
  actions:
    arms:
      params:
        gravity_compensation: true
