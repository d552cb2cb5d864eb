name: tumble
description: >-
  Tip an object over one of its edges: from face contact (dbl-f1) the object rotates
  about an edge in line contact with the floor (dbl-l) and comes to rest on another
  face (dbl-f2). Paper Sec. III-C.
states: [sep1, dbl-f1, dbl-l, dbl-f2, sep2]
arms: [single, dual]
