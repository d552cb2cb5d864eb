name: lift-up
description: >-
  Lift an object off its support, carry it, and put it down (the basket): grasp it in
  face contact with the floor, rise (dbl-f1->co, detected by saturation of the
  estimated OE reaction force), carry it with its estimated mass and COM added to the
  robot model (co-manip), land it on the target support (co->dbl-f2), release.
  Paper Sec. III-C and Fig. 4.
states: [sep1, dbl-f1, co, dbl-f2, sep2]
arms: [single, dual]
