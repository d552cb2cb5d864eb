name: pivot-line
description: >-
  Pivoting, line-contact variant (sep1, dbl-f1, dbl-l1, dbl-l2, dbl-f2, sep2): tilt the
  object onto one bottom edge (dbl-l1), walk it over to another edge (dbl-l1->dbl-l2),
  put it down (dbl-l2->dbl-f2), and repeat from dbl-f1->dbl-l1 until the objective pose
  is reached. Named `pivot-line` because the paper's experiment uses the point variant
  under the plain name `pivot` (see pivot.yaml).
states: [sep1, dbl-f1, dbl-l1, dbl-l2, dbl-f2, sep2]
arms: [single, dual]
loops:
  - from: dbl-f2-manip
    to: dbl-f1->dbl-l1
    outcome: not-converged
    description: objective position and orientation not reached yet; pivot one more step
