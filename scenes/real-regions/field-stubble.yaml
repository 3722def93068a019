# Regions of field-stubble (docs/realism.md): our own annotations of footage the project does not ship.
# Footage: /work/shared/real/field-stubble (four 1920x1080 JPEG stills; see its README; never copy it
# into the repository). Shapes are in native pixels: boxes [x_min, y_min, x_max, y_max] or polygons
# [[x, y], ...] (docs/dataset-format.md conventions). Drawn by eye on 2-3x zoomed crops with a pixel grid.
# - people: the person's box, from the top of the head to the shoes, including the hands.
# - ignore: the false-colour speckle rectangle the source drew around the person (an overlay, not
#   scene content); it lies almost wholly inside the person's box (people wins where they overlap).
# - markers: the white and yellow discs lying along the string at the edge of the track, grown by
#   about 3 px (drawn, not detected: the yellow ones are saturated, and the stubble has bright straws).
# - paths: the dirt track (the lower part of the frame).
# Open ground is everything else, >= 8 px from any region: the stubble field and the grassy, littered
# verge between it and the track (and, in the last still, the grass strip below the track).
format: wavebench-regions/1
description: one person on a dirt track beside a stubble field, low oblique, about 10 m
image_size: [1920, 1080]
frames:
  S1_clapping_HD_32.jpg:
    people: [[930, 670, 1102, 1028]]
    ignore: [[932, 692, 1100, 1002]]
    markers: [[149, 803, 198, 834], [1095, 780, 1143, 817]]
    paths: [[[0, 850], [1920, 835], [1920, 1080], [0, 1080]]]
  S1_hittingBottle_toLeft_HD_169.jpg:
    people: [[1010, 610, 1158, 952]]
    ignore: [[1009, 632, 1156, 950]]
    markers: [[875, 694, 927, 729], [1809, 656, 1862, 695]]
    paths: [[[0, 770], [1920, 750], [1920, 1080], [0, 1080]]]
  S1_kicking_toRight_HD_383.jpg:
    people: [[842, 597, 1062, 956]]
    ignore: [[836, 612, 1040, 945]]
    markers: [[442, 688, 489, 734], [1376, 665, 1421, 705]]
    paths: [[[0, 770], [1920, 760], [1920, 1080], [0, 1080]]]
  S1_punching_toLeft_sideView_HD_299.jpg:
    people: [[868, 519, 986, 818]]
    ignore: [[849, 532, 988, 802]]
    markers: [[127, 655, 168, 677], [1688, 626, 1730, 657], [967, 995, 1017, 1026], [0, 1035, 41, 1062]]
    paths: [[[0, 705], [1920, 695], [1920, 1000], [0, 1005]]]
