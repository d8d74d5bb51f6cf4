# Your bones for `elbowsim register`: meshes from a CT segmentation (millimetres, in the
# scanner's LPS frame, as 3D Slicer exports them) and the landmarks picked on them in Slicer.
bodies:
  humerus:
    mesh: humerus_ct.obj
    scale: 0.001                  # mm -> m
    landmarks: humerus.mrk.json   # Slicer markups JSON (LPS)
  ulna:
    mesh: ulna_ct.obj
    scale: 0.001
    landmarks: ulna.fcsv          # legacy Slicer .fcsv (LPS)
  radius:
    mesh: radius_ct.obj
    scale: 0.001
    landmarks: radius.fcsv        # an older Slicer's .fcsv in RAS: converted to the mesh's LPS
