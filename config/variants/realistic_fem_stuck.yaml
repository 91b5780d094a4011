# The realistic gears with the finite-element crack model (gearlib.physics.fem) instead of the potential
# energy method, crack faces stuck: the crack model is an unmeasured assumption, and detection stated
# over PEM and both FE faces is its band (README: the crack model).
extends: realistic                 # everything else is config/variants/realistic.yaml
purpose: >-
  the realistic dataset under the finite-element crack, stuck crack faces: with the other crack models,
  how much a detection figure on real gears depends on the crack model, which no measurement here fixes
stiffness:
  method: fem
fem:
  crack_face_friction: stuck
