"""The true numeric tolerances of tritex, in one place (like trimesh's ``tol``): how close is
the same, how thin is degenerate. The algorithms' knobs live with their stage, in its options
dataclass (:class:`tritex.Options`).

Lengths named ``*_REL`` are fractions of the mesh's bounding-box diagonal; areas named
``*_REL2`` are fractions of the diagonal squared.
"""

# Vertices closer than this are welded when a mesh is loaded.
MERGE_REL = 1e-10
# Faces with less area than this are degenerate and dropped when a mesh is loaded.
DEGENERATE_AREA_REL2 = 1e-16
# Every texture vertex and output vertex lies this close to the input surface.
ON_SURFACE_REL = 1e-9
# Rays cast into the solid start this far inside the surface.
RAY_OFFSET_REL = 1e-6

# Texture vertices with a barycentric coordinate below this are snapped onto the face's edge
# (two below: onto its vertex), so no sliver is cut between a point and a nearby edge.
SNAP_BARY = 1e-6
# Triangles whose smallest angle has a sine at most this are degenerate: never emitted.
SLIVER_SINE = 1e-12
# A free point this close (barycentric) to a side of the triangle holding it splits the side.
POINT_ON_SIDE_BARY = 1e-9
# Geodesic path points are matched to mesh vertices and edges within this.
PATH_POINT_REL = 1e-9
# A path point matched farther than this from its edge means the matching failed;
# potpourri3d's points can lie a few 1e-9 off on fans of slivers (docs/decisions.md, geodesics).
PATH_POINT_OFF_REL = 1e-7
# No texture vertex comes within this x L of another (a repair's slide there is dropped, a
# bisection splits its geodesic off the middle): two vertices that close are one.
REPAIR_MIN_GAP = 0.01

# A face whose corners all lie on its patch's boundary and whose tile-space area (x2) is below
# this (tile area 0.43) lies along one side: it is split open like an exactly collinear one.
FLAT_FACE_UV_AREA = 1e-12
# A tile-space point further than this outside the tile is outside it.
FREE_SIDE_OUTSIDE = 1e-12

# Photo tiles' graph cut (tiles/graphcut.py).
GRAPHCUT_INFINITY = 1e9  # capacity of a forbidden choice
