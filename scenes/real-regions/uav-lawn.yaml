# Regions of uav-lawn (docs/realism.md): our own annotations of footage the project does not ship.
# Footage: /work/shared/real/uav-lawn (frame0001..0100.jpg, 1280x720; see its README; never copy it
# into the repository). Boxes are in those frames' native pixels, [x_min, y_min, x_max, y_max]
# (docs/dataset-format.md conventions). The person box of every frame was found as the dark blob
# on the grass and checked by eye on a contact sheet of all 100 frames, then grown by 2 px per side.
# The white survey discs are found by the marker detector (markers: auto). There are no trees,
# visible shadows (overcast). paths: the paved path in the top-right corner (with what lies beyond
# it); the camera hovers, so it is the same polygon in every frame. The pinkish worn patches are
# lawn. Open ground is everything not in another region, >= 8 px away from them.
format: wavebench-regions/1
description: one person walking on a mown lawn with white survey discs, from about 10 m (overcast)
image_size: [1280, 720]
all_frames:
  markers: auto
  paths: [[[1120, 0], [1280, 0], [1280, 72], [1258, 62], [1218, 44], [1168, 20]]]
frames:
  frame0001.jpg: {people: [[570, 539, 639, 645]]}
  frame0002.jpg: {people: [[571, 538, 639, 645]]}
  frame0003.jpg: {people: [[575, 538, 640, 645]]}
  frame0004.jpg: {people: [[581, 538, 640, 645]]}
  frame0005.jpg: {people: [[587, 537, 641, 645]]}
  frame0006.jpg: {people: [[594, 537, 640, 645]]}
  frame0007.jpg: {people: [[603, 537, 641, 645]]}
  frame0008.jpg: {people: [[611, 536, 643, 645]]}
  frame0009.jpg: {people: [[616, 535, 649, 644]]}
  frame0010.jpg: {people: [[619, 535, 651, 644]]}
  frame0011.jpg: {people: [[621, 535, 661, 644]]}
  frame0012.jpg: {people: [[621, 534, 671, 643]]}
  frame0013.jpg: {people: [[622, 535, 681, 644]]}
  frame0014.jpg: {people: [[621, 535, 686, 643]]}
  frame0015.jpg: {people: [[622, 534, 692, 643]]}
  frame0016.jpg: {people: [[622, 534, 694, 643]]}
  frame0017.jpg: {people: [[623, 534, 695, 643]]}
  frame0018.jpg: {people: [[625, 533, 697, 643]]}
  frame0019.jpg: {people: [[628, 533, 699, 643]]}
  frame0020.jpg: {people: [[632, 532, 698, 641]]}
  frame0021.jpg: {people: [[637, 531, 698, 641]]}
  frame0022.jpg: {people: [[644, 529, 698, 637]]}
  frame0023.jpg: {people: [[652, 529, 699, 637]]}
  frame0024.jpg: {people: [[657, 528, 697, 636]]}
  frame0025.jpg: {people: [[668, 528, 700, 636]]}
  frame0026.jpg: {people: [[672, 527, 704, 636]]}
  frame0027.jpg: {people: [[675, 527, 709, 636]]}
  frame0028.jpg: {people: [[677, 527, 712, 635]]}
  frame0029.jpg: {people: [[678, 526, 723, 634]]}
  frame0030.jpg: {people: [[677, 526, 732, 634]]}
  frame0031.jpg: {people: [[679, 527, 741, 634]]}
  frame0032.jpg: {people: [[678, 527, 745, 634]]}
  frame0033.jpg: {people: [[679, 527, 748, 634]]}
  frame0034.jpg: {people: [[679, 526, 749, 633]]}
  frame0035.jpg: {people: [[681, 526, 750, 632]]}
  frame0036.jpg: {people: [[683, 526, 750, 632]]}
  frame0037.jpg: {people: [[687, 524, 751, 631]]}
  frame0038.jpg: {people: [[691, 524, 750, 629]]}
  frame0039.jpg: {people: [[697, 523, 751, 627]]}
  frame0040.jpg: {people: [[704, 521, 750, 628]]}
  frame0041.jpg: {people: [[713, 521, 750, 627]]}
  frame0042.jpg: {people: [[721, 520, 753, 627]]}
  frame0043.jpg: {people: [[724, 519, 758, 628]]}
  frame0044.jpg: {people: [[726, 518, 765, 627]]}
  frame0045.jpg: {people: [[726, 518, 770, 627]]}
  frame0046.jpg: {people: [[728, 518, 776, 627]]}
  frame0047.jpg: {people: [[728, 517, 782, 627]]}
  frame0048.jpg: {people: [[731, 517, 789, 627]]}
  frame0049.jpg: {people: [[730, 517, 792, 627]]}
  frame0050.jpg: {people: [[732, 516, 795, 627]]}
  frame0051.jpg: {people: [[731, 515, 795, 627]]}
  frame0052.jpg: {people: [[734, 514, 799, 627]]}
  frame0053.jpg: {people: [[736, 513, 800, 627]]}
  frame0054.jpg: {people: [[742, 513, 803, 626]]}
  frame0055.jpg: {people: [[746, 512, 803, 624]]}
  frame0056.jpg: {people: [[753, 511, 805, 622]]}
  frame0057.jpg: {people: [[759, 509, 805, 617]]}
  frame0058.jpg: {people: [[767, 508, 807, 617]]}
  frame0059.jpg: {people: [[770, 507, 805, 616]]}
  frame0060.jpg: {people: [[774, 506, 809, 615]]}
  frame0061.jpg: {people: [[778, 506, 812, 614]]}
  frame0062.jpg: {people: [[782, 505, 817, 614]]}
  frame0063.jpg: {people: [[781, 505, 825, 614]]}
  frame0064.jpg: {people: [[782, 505, 834, 614]]}
  frame0065.jpg: {people: [[782, 505, 840, 614]]}
  frame0066.jpg: {people: [[783, 506, 846, 614]]}
  frame0067.jpg: {people: [[784, 506, 849, 615]]}
  frame0068.jpg: {people: [[785, 506, 851, 614]]}
  frame0069.jpg: {people: [[787, 505, 852, 614]]}
  frame0070.jpg: {people: [[790, 506, 854, 613]]}
  frame0071.jpg: {people: [[791, 505, 853, 612]]}
  frame0072.jpg: {people: [[796, 504, 854, 612]]}
  frame0073.jpg: {people: [[801, 503, 855, 609]]}
  frame0074.jpg: {people: [[809, 502, 856, 606]]}
  frame0075.jpg: {people: [[816, 501, 856, 607]]}
  frame0076.jpg: {people: [[825, 500, 860, 607]]}
  frame0077.jpg: {people: [[828, 499, 866, 607]]}
  frame0078.jpg: {people: [[831, 499, 873, 608]]}
  frame0079.jpg: {people: [[832, 498, 878, 608]]}
  frame0080.jpg: {people: [[835, 498, 883, 608]]}
  frame0081.jpg: {people: [[836, 497, 888, 609]]}
  frame0082.jpg: {people: [[838, 497, 893, 609]]}
  frame0083.jpg: {people: [[840, 497, 898, 609]]}
  frame0084.jpg: {people: [[842, 496, 900, 609]]}
  frame0085.jpg: {people: [[845, 496, 904, 609]]}
  frame0086.jpg: {people: [[846, 496, 907, 609]]}
  frame0087.jpg: {people: [[849, 494, 910, 609]]}
  frame0088.jpg: {people: [[851, 493, 910, 608]]}
  frame0089.jpg: {people: [[856, 492, 913, 606]]}
  frame0090.jpg: {people: [[859, 490, 912, 604]]}
  frame0091.jpg: {people: [[864, 489, 914, 599]]}
  frame0092.jpg: {people: [[867, 488, 912, 597]]}
  frame0093.jpg: {people: [[872, 487, 914, 595]]}
  frame0094.jpg: {people: [[873, 485, 912, 592]]}
  frame0095.jpg: {people: [[877, 484, 914, 592]]}
  frame0096.jpg: {people: [[879, 484, 916, 592]]}
  frame0097.jpg: {people: [[882, 483, 920, 592]]}
  frame0098.jpg: {people: [[885, 483, 928, 593]]}
  frame0099.jpg: {people: [[886, 483, 933, 593]]}
  frame0100.jpg: {people: [[886, 483, 937, 593]]}
