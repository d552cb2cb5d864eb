name: push-pull
description: >-
  Graspless pushing or pulling of an object that keeps face contact with the floor
  (cart, shelf, door): reach, make OR contact (grasp a handle or press), move the
  object while it slides or rolls on its support, release. Paper Sec. III-C.
  The tumbling detector on dbl-f-manip (Sec. VI-A: shelf inclination estimated from
  the hands' orientations) asks for a switch to the next primitive by priority, since
  re-trying the same push cannot stop an object that tumbles (Sec. V-C (c)). The
  joint-overload detector (an arm joint's measured torque near its limit, robot.yaml
  joint_overload) asks for a switch too: the next primitive may be more powerful, e.g.
  two arms instead of one (Sec. V-C (c), after ref. [10]).
states: [sep1, dbl-f, sep2]
arms: [single, dual]
detectors:
  - phase: dbl-f-manip
    outcome: tumbling
    recovery: switch
    description: object inclination above threshold while pushing
  - phase: dbl-f-manip
    outcome: joint-overload
    recovery: switch
    description: an arm joint's torque above its overload fraction for the hold time
