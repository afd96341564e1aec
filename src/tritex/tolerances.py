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

# Texture mesh remeshing (surface/texture_mesh/remesh.py): Botsch-Kobbelt iterations of the main
# pass and of the pass that re-settles the interior after boundary loops are resampled.
REMESH_ITERATIONS = 5
REMESH_BOUNDARY_ITERATIONS = 5
# The count of texture triangles is corrected towards area / (sqrt(3)/4 L^2) when it is off by
# more than this fraction, by at most this many extra passes on the coarse result.
REMESH_COUNT_TOLERANCE = 0.07
REMESH_CALIBRATION_ROUNDS = 3
# A closed component with more than max(PROXY_MIN_FACES, 2 x PROXY_FACES_PER_TRIANGLE) faces
# per texture triangle is remeshed from a copy decimated to PROXY_FACES_PER_TRIANGLE faces per
# texture triangle (surface/texture_mesh/proxy.py; the remesher's first pass over the input is
# most of its time: docs/decisions.md, proxy).
PROXY_MIN_FACES = 200_000
PROXY_FACES_PER_TRIANGLE = 3.0
# A component with boundary loops is decimated from PROXY_OPEN_MIN_FACES faces (below, its
# remesh costs less than the thickness rays and the collapses), keeping its faces within
# PROXY_OPEN_RIM x L of a loop (and on thin parts) as they are.
PROXY_OPEN_MIN_FACES = 50_000
PROXY_OPEN_RIM = 1.0
# The remesher splits no edge with a boundary or feature vertex at an end, so a source edge
# longer than SOURCE_MAX_EDGE x the target length is split first (a CAD part's few long faces).
# 1.0: best or near it on every CAD shape scanned (docs/decisions.md, proxy).
SOURCE_MAX_EDGE = 1.0
# A texture triangle whose normal has at most this cosine with the surface normals under its
# corners is folded flat over the surface (a remeshing fold-over): the texture mesh is invalid.
# Between this and 0 it is "sideways" (laid across a limb thinner than L): reported.
FOLDED_FACING = -0.5
# No boundary texture edge spans an arc of its hole bulging into the surface by more than this
# fraction of its chord (a circular arc of 2 x 33 degrees): beyond, interior neighbours are
# hidden behind the arc and their geodesics hug the hole.
BOUNDARY_BULGE_MAX = 0.15
# A loop whose equal-chord points come out with a chord under HOLE_EDGE_MIN x L (a hole about L
# across that wiggles) is walked from HOLE_PHASES phases, and keeps the longest shortest chord
# (surface/texture_mesh/remesh.py; the three points farthest apart did worse: docs/decisions.md,
# holes).
HOLE_EDGE_MIN = 0.5
# Outer boundary loops are sampled by dynamic programming (texture_mesh/boundary_samples.py):
# candidates every BOUNDARY_CANDIDATE_STEP x L, chords within BOUNDARY_CHORD_RANGE x L (arcs up to
# BOUNDARY_ARC_REACH x the longest), edges
# costing (chord / L - 1)^2 plus BOUNDARY_OUT_WEIGHT x (bulge out / L)^2 and BOUNDARY_IN_WEIGHT x
# (inward bulge past BOUNDARY_BULGE_MAX x chord / L)^2, corners BOUNDARY_ANGLE_WEIGHT x (their
# per-triangle angle's offset from 60 degrees / 60)^2, the best of BOUNDARY_STARTS starts.
# Weights 5 and 0.5: the lowest p95 of those scanned (docs/decisions.md, boundary sampling).
BOUNDARY_CANDIDATE_STEP = 0.1
BOUNDARY_CHORD_RANGE = (0.6, 1.5)
BOUNDARY_ARC_REACH = 1.5
BOUNDARY_OUT_WEIGHT = 5.0
BOUNDARY_IN_WEIGHT = 5.0
BOUNDARY_ANGLE_WEIGHT = 0.5
BOUNDARY_STARTS = 3
HOLE_PHASES = 8
# Texture meshes refined on thin parts (texture_mesh(refine_thin=True)): parts thinner than
# THIN_THICKNESS x L keep the vertices of a remesh at L / THIN_REFINE (2 x and L / 2.5 left
# crossings: docs/decisions.md, thin parts).
THIN_THICKNESS = 3.0
THIN_REFINE = 3.0
# Repair (surface/tiling/repair.py) remeshes the thin parts within THIN_NEAR x L of the ends of
# texture edges it would otherwise bisect there at L / THIN_REPAIR_REFINE (L / 3 tiled no better
# than L / 2 and spread the edge lengths: docs/decisions.md, thin parts).
THIN_NEAR = 2.0
# Once a tiling is valid, input vertices farther than TIP_DISTANCE x L from the texture mesh
# (and farther than (TIP_NEAR + 1) x L from a boundary loop) are on cut-off tips (claws, ear
# tips); the farthest, TIP_SPACING x L apart, have the component remeshed at L / TIP_REFINE
# within TIP_NEAR x L, kept if the tiling's conformal p95 falls. A rebuild that does not tile
# is followed by the next (near, refine) of TIP_ATTEMPTS (a new draw of the holes' resampling
# each: a rebuild can leave crossings at a torn hole). (1.5, 3, 1.0): the best of the
# (near, refine, distance) scanned that tiles in few rounds (docs/decisions.md, thin parts).
# Only tried where patches of more than TIP_WRAPPED_RATIO times their flat triangle's area
# (geodesic sides) cover TIP_WRAPPED_AREA of the surface or more: p95 is about the worst 5%,
# and trying below that costs time and keeps nothing.
TIP_WRAPPED_RATIO = 3.0
TIP_WRAPPED_AREA = 0.01
TIP_DISTANCE = 1.0
TIP_SPACING = 1.0
TIP_NEAR = 1.5
TIP_REFINE = 3.0
TIP_ATTEMPTS = ((TIP_NEAR, TIP_REFINE), (TIP_NEAR, TIP_REFINE), (2.0, 3.0))
THIN_REPAIR_REFINE = 2.0
# Rays cast into the solid start this far (x diagonal) inside the surface.
RAY_OFFSET_REL = 1e-6
# More than this fraction of sideways triangles: the scale is too coarse for the component.
SIDEWAYS_MAX_FRACTION = 0.01
# Each time a component's texture mesh fails its checks at length L, retry at L / this factor.
REFINE_FACTOR = 1.4
REFINE_MAX_TRIES = 6
# Draws of a component with boundary loops at each length before it is refined further,
# while a draw is invalid or has an angle under SLIVER_ANGLE_DEG (issue 2: none under 15), round
# which crowded interior vertices are collapsed first (texture_mesh/remesh._without_slivers).
BOUNDARY_DRAWS = 3
SLIVER_ANGLE_DEG = 15.0

# Surface tiling
# Texture vertices with a barycentric coordinate below this are snapped onto the face's edge
# (two below: onto its vertex), so no sliver is cut between a point and a nearby edge.
SNAP_BARY = 1e-6
# Triangles whose smallest angle has a sine at most this are degenerate: never emitted.
SLIVER_SINE = 1e-12
# A free point this close (barycentric) to a side of the triangle holding it splits the side.
POINT_ON_SIDE_BARY = 1e-9
# Geodesic path points are matched to mesh vertices and edges within this (x diagonal).
PATH_POINT_REL = 1e-9
# A path point matched farther than this (x diagonal) from its edge means the matching failed;
# potpourri3d's points can lie a few 1e-9 off on fans of slivers (docs/decisions.md, geodesics).
PATH_POINT_OFF_REL = 1e-7
# Repair rounds trace their few new edges on the faces within this many chord lengths of each
# edge's midpoint (surface/cut/geodesics.py), not on the whole mesh.
GEODESIC_REGION = 2.0
# More edges than this in a round are traced by boxes or one solver instead (finding the faces
# around each costs more than a solver over a mesh of 100k faces).
GEODESIC_LOCAL_MAX_EDGES = 500
# A refined mesh of GEODESIC_CHUNKED_FACES faces or more is traced box by box, in worker
# processes, each box holding about GEODESIC_CHUNK_FACES faces (a solver's build time grows
# faster than its size: docs/decisions.md, geodesics).
GEODESIC_CHUNKED_FACES = 300_000
GEODESIC_CHUNK_FACES = 60_000
# A region holds the cells (faces nearest a texture vertex) of its texture vertices and of those
# this many texture edges away.
GEODESIC_CELL_RINGS = 2
# Geodesic relaxation of the texture mesh after tiling (surface/tiling/geodesic_relax.py): when the
# geodesic shape p95 of its triangles is above GEODESIC_RELAX_ABOVE_P95, the interior vertices of
# triangles distorted past GEODESIC_RELAX_DISTORTION take GEODESIC_RELAX_STEP of a step (to the
# least MIPS energy of their geodesic star, or else to their neighbours' geodesic centroid), for
# up to GEODESIC_RELAX_ROUNDS rounds that each lower the conformal p95 of the UV map by
# GEODESIC_RELAX_MIN_GAIN; a vertex whose edges then cross is put back, up to
# GEODESIC_RELAX_SETTLE_TRIES cuts a round. Rounds are judged by the UV map's p95, not the
# geodesic shapes' (which misjudge big patches with near-equal sides); below 1.45 a round (a cut
# of the whole mesh) is not worth its time, and rounds past 3 gain little for their time
# (docs/decisions.md, geodesic relaxation).
GEODESIC_RELAX_ABOVE_P95 = 1.45
GEODESIC_RELAX_DISTORTION = 1.2
GEODESIC_RELAX_STEP = 0.8
GEODESIC_RELAX_ROUNDS = 3
GEODESIC_RELAX_MIN_GAIN = 0.003
GEODESIC_RELAX_SETTLE_TRIES = 3
# The UV systems (mean-value, LSCM) are solved in runs of whole patches of about this many
# unknowns, one factorisation each, UV_SOLVE_THREADS at a time (smaller runs and two threads
# solved faster: docs/decisions.md, UV).
UV_BLOCK_UNKNOWNS = 50_000
UV_SOLVE_THREADS = 2
# Processes tracing those boxes at once (no more than the machine's cores).
GEODESIC_WORKERS = 2
# Rounds of local texture-mesh repair (slides, flips, bisections) before tiling gives up: a
# slit tip in a boundary takes three (slide, slide back, split) and flips after, two slits
# about nine.
REPAIR_MAX_ROUNDS = 12
# A defective texture edge shorter than REPAIR_MIN_BISECT x L is not bisected again (three
# halvings of L): where bisection keeps failing, edges otherwise shrink to zero length, whose
# geodesic geometry-central does not return.
REPAIR_MIN_BISECT = 0.125
# A tiling with BROKEN_AREA of its surface or more mapped with conformal distortion over
# BROKEN_DISTORTION smears its tiles (surface/tiling/loop.py): it fails like crossing geodesics.
BROKEN_DISTORTION = 10.0
BROKEN_AREA = 0.02
# A tiling that fails suggests an edge length this many times the one it had.
TILING_FINER_HINT = 0.7
# A texture mesh draw that does not tile is followed by TILING_SEED_TRIES - 1 other seeds, then
# the same at REFINE_FACTOR times finer lengths, at most TILING_FINER_TRIES times
# (surface/tiling/draws.py; a few seeds reach a draw that tiles: docs/decisions.md, draws).
TILING_SEED_TRIES = 3
TILING_FINER_TRIES = 2
# No repair move puts a texture vertex within REPAIR_MIN_GAP x L of another: a slide to such a
# place is dropped (its geodesic would hug the boundary up to the next boundary vertex), a
# bisection there splits its geodesic at these fractions instead (an edge flipped back runs
# through the vertex that bisected it).
REPAIR_MIN_GAP = 0.01
REPAIR_OFF_MIDDLE = (0.35, 0.65)
# A repair flip needs its quad strictly convex: each of the two corners the flipped edge joins
# has an intrinsic angle below this (degrees). At 180 the new diagonal's geodesic runs through
# that corner (a vertex that bisected the diagonal in an earlier round).
REPAIR_FLIP_MAX_CORNER_DEG = 175.0
# Passes that split faces with all three corners on one patch side (flat in UV); each pass
# splits every such face whose edge is not shared with another one being split.
FLAT_FACE_PASSES = 4
# A face whose corners all lie on its patch's boundary and whose tile-space area (x2) is below
# this (tile area 0.43) lies along one side: it is split open like an exactly collinear one.
FLAT_FACE_UV_AREA = 1e-12
# Boundary patches with their input-boundary sides free (surface/uv/free_side.py): a free
# point further than FREE_SIDE_OUTSIDE outside the tile is put on the line of that tile edge
# and the map solved again, up to FREE_SIDE_SOLVES solves (2-3 usually settle it); a patch
# still outside keeps another map.
FREE_SIDE_OUTSIDE = 1e-12
FREE_SIDE_SOLVES = 5
# Every patch's UVs are then refined by MIPS (surface/uv/mips.py): Gauss-Seidel sweeps of one
# Newton step per point (or per shared side point, gliding), halved up to MIPS_BACKTRACKS
# times, until a sweep lowers the energy by under MIPS_SWEEP_GAIN of it or after MIPS_SWEEPS;
# no face of a moved point's star falls below MIPS_AREA_FLOOR x its UV area at the start of
# the sweep; a point stops when Newton's predicted decrease is below MIPS_DECREMENT x its
# star's energy, and moves only with a face of distortion above MIPS_ACTIVE around it, in a
# patch with a face above MIPS_PATCH_ACTIVE (the other patches are not even set up). The gain
# bar, not MIPS_SWEEPS, ends most runs; the active bars trade a little p95 for half the time
# or less (docs/decisions.md, MIPS).
MIPS_SWEEPS = 60
MIPS_BACKTRACKS = 10
MIPS_AREA_FLOOR = 0.2
MIPS_DECREMENT = 1e-6
MIPS_ACTIVE = 1.2
MIPS_PATCH_ACTIVE = 1.5
MIPS_SWEEP_GAIN = 1e-4
# Shared sides reparameterised (surface/uv/sides.py): each step along a side at least
# SIDE_MIN_STEP times its arc-length step, so that the boundary stays strictly monotone (0.3
# and 0.6 measured the same: docs/decisions.md, conformal sides).
SIDE_MIN_STEP = 0.3
# Only patches whose flat triangle (geodesic sides) has conformal distortion above
# SIDE_REPARAM_SHAPE, or whose area is more than SIDE_REPARAM_AREA off that triangle's, get the
# sliding map: a little p95 for about a third of the patches' work (docs/decisions.md).
SIDE_REPARAM_SHAPE = 1.2
SIDE_REPARAM_AREA = 0.2

# Photo tiles' graph cut (tiles/graphcut.py).
GRAPHCUT_INFINITY = 1e9  # capacity of a forbidden choice

# A texture triangle is poor, worth improving (texture_mesh/improve.py) and its star crowded
# (texture_mesh/density.py), with an angle under this (issue 2 counts triangles with every angle at
# least 30 degrees); improve.py also counts one with an angle over 180 - 2 x this.
POOR_ANGLE_DEG = 30.0
# Regular texture triangles (texture_mesh/remesh.py, conformal_relax.py, valence_flips.py,
# boundary_slide.py). Flip + relax rounds of the clean-up of poor triangles before the conformal
# relaxation, which does the rest (more rounds gained nothing, one can leave a fold on a thin
# torus: docs/decisions.md, regularisation).
IMPROVE_ROUNDS = 2
# Conformal relaxation of the texture mesh (texture_mesh/conformal_relax.py): Gauss-Seidel sweeps of
# Newton steps on each free vertex's star (MIPS energy of the map onto the equilateral tile),
# each step halved at most RELAX_BACKTRACKS times; no star triangle's area may fall below
# RELAX_AREA_FLOOR of what it was at the start of the sweep.
RELAX_SWEEPS = 2
RELAX_NEWTON_STEPS = 3
RELAX_BACKTRACKS = 8
RELAX_AREA_FLOOR = 0.2
# Rounds of RELAX_SWEEPS sweeps and a boundary slide (docs/decisions.md, regularisation).
REGULARISE_ROUNDS = 3
# A collapse or split that removes a texture triangle laid sideways across a thin limb must
# leave every triangle it makes facing the surface with a cosine over this
# (surface/texture_mesh/sideways.py).
SIDEWAYS_FIX_FACING = 0.1
# A sideways triangle is split at the input vertex farthest from it, among those closest to it
# and within this x its mean edge length (a split at a far tip leaves three long edges).
SIDEWAYS_TIP_REACH = 1.0
# Density next to outlines (surface/texture_mesh/density.py): interior vertices with an edge
# under DENSITY_SHORT x L are collapsed and edges over DENSITY_LONG x L split, in at most
# DENSITY_ROUNDS rounds; short edges are collapsed only while the triangle count is over
# (1 - DENSITY_COUNT_MARGIN), long ones split while under (1 + DENSITY_COUNT_MARGIN) x
# area / (sqrt(3)/4 L^2) (issue 2 allows 10%). A shorter DENSITY_LONG splits more and spreads
# the edge lengths; a wider margin lets the count drift (docs/decisions.md, density).
DENSITY_SHORT = 0.65
DENSITY_LONG = 1.45
DENSITY_ROUNDS = 4
DENSITY_COUNT_MARGIN = 0.05
# After each round, DENSITY_REGULARISE_ROUNDS relaxation rounds (1 can leave a triangle under 30
# degrees) within DENSITY_BAND_RINGS rings of the outlines.
DENSITY_REGULARISE_ROUNDS = 2
DENSITY_BAND_RINGS = 3
# Components whose edge CV is over SPREAD_CV (issue 2's figure) have their positions settled
# against it and, with at most SPREAD_MAX_TRIANGLES texture triangles, are searched for flips,
# splits and collapses that lower it (surface/texture_mesh/edge_spread.py): positions settled in
# up to SPREAD_SETTLE_ROUNDS rounds of SPREAD_ITERATIONS L-BFGS steps (each put back onto the
# surface), and
# SPREAD_MOVE_ITERATIONS within two rings of each move, which is kept when it lowers the
# objective by SPREAD_MIN_GAIN, up to SPREAD_MAX_MOVES moves. Penalty weight SPREAD_PENALTY on
# angles under SPREAD_ANGLE_DEG, on triangles with less than SPREAD_MIN_AREA x L^2 of area along the
# surface, on boundary edges under HOLE_EDGE_MIN x L and on arcs over SLIDE_MAX_ARC_RATIO x their
# chord. A result may have at most SPREAD_MAX_POOR of its triangles under 30 degrees.
SPREAD_CV = 0.15
SPREAD_ANGLE_DEG = 31.0  # the angle penalty's threshold: a degree of room over 30
SPREAD_MAX_TRIANGLES = 400
SPREAD_ITERATIONS = 20
SPREAD_SETTLE_ROUNDS = 20
SPREAD_MOVE_ITERATIONS = 20
SPREAD_MIN_GAIN = 1e-5
# Moves are tried on the edges more than SPREAD_MIN_DEVIATION off the mean length (the moves
# kept lie there: docs/decisions.md, edge spread).
SPREAD_MIN_DEVIATION = 0.15
SPREAD_MAX_MOVES = 200
SPREAD_PENALTY = 50.0
SPREAD_MIN_AREA = 0.1
SPREAD_MAX_POOR = 0.01
# Its boundary edges may not cut off more of the outline than before: their summed arc-over-chord
# ratios beyond SLIDE_MAX_ARC_RATIO may grow by this much at most.
SPREAD_ARC_SLACK = 0.05
# Valence flips (at most FLIP_ROUNDS rounds) may not raise the pair's largest MIPS energy
# beyond FLIP_VALENCE_MAX_MIPS (K = 2); boundary vertices weigh FLIP_BOUNDARY_WEIGHT.
FLIP_ROUNDS = 10
FLIP_VALENCE_MAX_MIPS = 2.5
FLIP_BOUNDARY_WEIGHT = 2.0
# Boundary vertices slide along the input's boundary to the best of 2 SLIDE_CANDIDATES + 1
# positions SLIDE_STEP x L apart (located among the segments at the SLIDE_NEAREST nearest input
# boundary vertices; a slide walks over at most SLIDE_MAX_SEGMENTS input segments).
SLIDE_STEP = 0.04
SLIDE_CANDIDATES = 4
SLIDE_NEAREST = 8
SLIDE_MAX_SEGMENTS = 64
# A slide keeps each boundary edge within this range x L (or no further out than it was).
SLIDE_EDGE_RANGE = (0.8, 1.2)
# Nor raise the ratio of the boundary's arc length to a boundary edge above this (or above what
# it was): slides otherwise walk a tip vertex back until its edge cuts the tip off, and that
# patch shrinks the texture (docs/decisions.md, regularisation).
SLIDE_MAX_ARC_RATIO = 1.25
# Where a hole's arcs bulge (surface/texture_mesh/remesh.py), points are added only while the
# boundary edges stay longer than this x L (0.7 spreads the edge lengths less than 0.5:
# docs/decisions.md, holes).
BOUNDARY_EDGE_MIN = 0.7

# Pictures (render/). The patch picture's views are as wide as the shape, up to
# PATCHES_MAX_ASPECT view heights. A contact-sheet view whose extent along one screen axis is
# under EDGE_ON of the other sees a flat shape edge on, and turns EDGE_ON_TILT degrees towards it.
PATCHES_MAX_ASPECT = 4.0
EDGE_ON = 0.05
EDGE_ON_TILT = 35.0
