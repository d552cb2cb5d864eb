name: pivot
description: >-
  Pivoting, point-contact variant (sep1, dbl-f1, dbl-p1, dbl-f2, sep2): tilt the object
  onto one bottom corner (dbl-f1->dbl-p1), rotate it about that corner (dbl-p1-manip),
  put it down again (dbl-p1->dbl-f2), and repeat from dbl-f1->dbl-p1 until the
  objective pose is reached. This variant is the one the paper's experiment runs on
  the shelf (Sec. VI-A returns to "dbl-f1 -> dbl-p1"), so it gets the plain name
  `pivot` that task files use; the line-contact variant is `pivot-line`.
states: [sep1, dbl-f1, dbl-p1, dbl-f2, sep2]
arms: [single, dual]
loops:
  - from: dbl-f2-manip
    to: dbl-f1->dbl-p1
    outcome: not-converged
    description: objective position and orientation not reached yet; pivot one more step
