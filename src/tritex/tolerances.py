"""Every tolerance and numeric constant of tritex, in one place (like trimesh's ``tol``).

Lengths named ``*_REL`` are fractions of the mesh's bounding-box diagonal; areas named
``*_REL2`` are fractions of the diagonal squared.
"""

# Vertices closer than this are welded when a mesh is loaded.
MERGE_REL = 1e-10
# Faces with less area than this are degenerate and dropped when a mesh is loaded.
DEGENERATE_AREA_REL2 = 1e-16
# Every texture vertex and output vertex lies this close to the input surface.
ON_SURFACE_REL = 1e-9

# Texture mesh quality targets (issue 2 figures) used by the remesher's own checks.
TEXTURE_MIN_ANGLE_DEG = 15.0
TEXTURE_GOOD_ANGLE_DEG = 30.0
