"""Options of the texture-mesh stage: remeshing, boundary loops, thin parts, regularisation,
density next to outlines and the edge-length spread. Lengths are in units of the target edge
length L unless a name says otherwise; why each default is what it is: docs/decisions.md."""

from __future__ import annotations

from dataclasses import dataclass

from ...options_fields import CheckedOptions, knob, stage


@dataclass(frozen=True)
class RemeshOptions(CheckedOptions):
    """Botsch-Kobbelt remeshing of each component (:mod:`.remesh`)."""

    # Iterations of the main pass.
    iterations: int = knob(5, 1, 50)
    # Iterations of the pass that re-settles the interior after the loops are resampled.
    boundary_iterations: int = knob(5, 1, 50)
    # The triangle count is corrected towards area / (sqrt(3)/4 L^2) when off by more than this...
    count_tolerance: float = knob(0.07, 0.0, 1.0)
    # ... in at most this many extra passes on the coarse result.
    calibration_rounds: int = knob(3, 0, 20)
    # Source edges longer than this (x L) are split first: the remesher splits no edge with a
    # boundary or feature vertex at an end (a CAD part's few long faces).
    source_max_edge: float = knob(1.0, 0.1, 10.0)
    # A triangle whose normal has at most this cosine with the surface under it is folded over
    # (invalid); between this and 0 it is "sideways", laid across a limb thinner than L.
    folded_facing: float = knob(-0.5, -1.0, 0.0)
    # More than this fraction of sideways triangles: the scale is too coarse for the component.
    sideways_max_fraction: float = knob(0.01, 0.0, 1.0)
    # A component whose texture mesh fails its checks at L is retried at L / this factor...
    refine_factor: float = knob(1.4, 1.05, 4.0)
    # ... at most this many times.
    refine_max_tries: int = knob(6, 1, 20)
    # Draws of a component with boundary loops at each length before refining, while a draw is
    # invalid or has an angle under sliver_angle_deg.
    boundary_draws: int = knob(3, 1, 20)
    # Triangles with an angle under this (degrees) are slivers: crowded vertices round them are
    # collapsed, and draws with them are drawn again.
    sliver_angle_deg: float = knob(15.0, 0.0, 60.0)


@dataclass(frozen=True)
class ProxyOptions(CheckedOptions):
    """Decimated copies the remesher starts from on large inputs (:mod:`.proxy`)."""

    # A closed component with more faces than max(this, 2 x faces_per_triangle per texture
    # triangle) is remeshed from a decimated copy.
    min_faces: int = knob(200_000, 0, 10**9)
    # Faces per texture triangle of that copy.
    faces_per_triangle: float = knob(3.0, 1.0, 100.0)
    # A component with boundary loops is decimated from this many faces...
    open_min_faces: int = knob(50_000, 0, 10**9)
    # ... keeping its faces within this (x L) of a loop, and on thin parts, as they are.
    open_rim: float = knob(1.0, 0.0, 10.0)


@dataclass(frozen=True)
class BoundaryOptions(CheckedOptions):
    """Samples of the boundary loops (:mod:`.boundary_samples`, holes in :mod:`.remesh`)."""

    # No boundary edge spans an arc bulging into the surface by more than this x its chord.
    bulge_max: float = knob(0.15, 0.01, 1.0)
    # Where a hole's arcs bulge, points are added only while boundary edges stay over this x L.
    edge_min: float = knob(0.7, 0.1, 1.0)
    # A hole loop whose shortest chord comes out under this x L is walked from hole_phases
    # phases, keeping the longest shortest chord.
    hole_edge_min: float = knob(0.5, 0.0, 1.0)
    hole_phases: int = knob(8, 1, 64)
    # Outer loops: dynamic-programming candidates every this x L...
    candidate_step: float = knob(0.1, 0.01, 0.5)
    # ... chords within this range x L ...
    chord_range: tuple = knob((0.6, 1.5), 0.1, 4.0)
    # ... arcs up to this x the longest chord ...
    arc_reach: float = knob(1.5, 1.0, 4.0)
    # ... edges costing (chord / L - 1)^2 + out_weight (bulge out / L)^2 + in_weight (inward
    # bulge past bulge_max x chord / L)^2, corners angle_weight (offset from 60 degrees / 60)^2.
    out_weight: float = knob(5.0, 0.0, 1000.0)
    in_weight: float = knob(5.0, 0.0, 1000.0)
    angle_weight: float = knob(0.5, 0.0, 1000.0)
    # The best of this many starts.
    starts: int = knob(3, 1, 64)


@dataclass(frozen=True)
class ThinPartOptions(CheckedOptions):
    """Denser texture meshes on thin parts and cut-off tips (:mod:`.remesh`, :mod:`.thickness`)."""

    # Parts thinner than this x L are thin.
    thickness: float = knob(3.0, 0.1, 20.0)
    # texture_mesh(refine_thin=True) remeshes them at L / this.
    refine: float = knob(3.0, 1.0, 10.0)
    # The tiling's repair remeshes thin parts within this x L of defective edges...
    near: float = knob(2.0, 0.1, 20.0)
    # ... at L / this.
    repair_refine: float = knob(2.0, 1.0, 10.0)
    # Input vertices farther than this x L from the texture mesh are on cut-off tips...
    tip_distance: float = knob(1.0, 0.1, 10.0)
    # ... of which the farthest, this x L apart, are refined ...
    tip_spacing: float = knob(1.0, 0.1, 10.0)
    # ... within tip_near x L at L / tip_refine ...
    tip_near: float = knob(1.5, 0.1, 10.0)
    tip_refine: float = knob(3.0, 1.0, 10.0)
    # ... and a rebuild that does not tile is followed by another draw, then by one at this
    # (near, refine).
    tip_retry: tuple = knob((2.0, 3.0), 0.1, 10.0)

    @property
    def tip_attempts(self) -> tuple:
        """The (near, refine) of each rebuild of the cut-off tips, in order."""
        first = (self.tip_near, self.tip_refine)
        return (first, first, self.tip_retry)


@dataclass(frozen=True)
class RelaxOptions(CheckedOptions):
    """Regularisation: clean-up of poor triangles and conformal relaxation (:mod:`.improve`,
    :mod:`.conformal_relax`)."""

    # A triangle with an angle under this (degrees) is poor, worth improving.
    poor_angle_deg: float = knob(30.0, 0.0, 60.0)
    # Flip + relax rounds of the clean-up of poor triangles.
    improve_rounds: int = knob(2, 0, 20)
    # Rounds of relaxation sweeps and a boundary slide...
    rounds: int = knob(3, 0, 20)
    # ... each of this many Gauss-Seidel sweeps ...
    sweeps: int = knob(2, 0, 20)
    # ... of this many Newton steps on each free vertex's star ...
    newton_steps: int = knob(3, 1, 20)
    # ... each halved at most this many times ...
    backtracks: int = knob(8, 0, 30)
    # ... and no star triangle's area falling below this fraction of its area at the sweep's
    # start.
    area_floor: float = knob(0.2, 0.0, 1.0)


@dataclass(frozen=True)
class DensityOptions(CheckedOptions):
    """Density next to outlines (:mod:`.density`)."""

    # Interior vertices with an edge under this x L are collapsed...
    short: float = knob(0.65, 0.0, 1.0)
    # ... and edges over this x L split ...
    long: float = knob(1.45, 1.0, 4.0)
    # ... in at most this many rounds ...
    rounds: int = knob(4, 0, 20)
    # ... while the count stays within (1 -/+ this) x area / (sqrt(3)/4 L^2).
    count_margin: float = knob(0.05, 0.0, 1.0)
    # Relaxation rounds after each round...
    regularise_rounds: int = knob(2, 0, 20)
    # ... within this many rings of the outlines.
    band_rings: int = knob(3, 0, 20)


@dataclass(frozen=True)
class SpreadOptions(CheckedOptions):
    """The edge-length spread (:mod:`.edge_spread`): positions settled against it, and on small
    components flips, splits and collapses that lower it."""

    # Components with an edge-length CV over this are treated.
    cv: float = knob(0.15, 0.0, 1.0)
    # Moves are searched on components of at most this many texture triangles.
    max_triangles: int = knob(400, 0, 10**6)
    # L-BFGS steps per settling round...
    iterations: int = knob(20, 1, 1000)
    # ... and rounds (each put back onto the surface).
    settle_rounds: int = knob(20, 0, 1000)
    # L-BFGS steps within two rings of each move.
    move_iterations: int = knob(20, 1, 1000)
    # A move is kept when it lowers the objective by this.
    min_gain: float = knob(1e-5, 0.0, 1.0)
    # Moves are tried on edges more than this off the mean length...
    min_deviation: float = knob(0.15, 0.0, 1.0)
    # ... up to this many.
    max_moves: int = knob(200, 0, 10**6)
    # Penalty weight on angles under angle_deg, on triangles with less than min_area x L^2 of
    # area, on short boundary edges and on arcs over the slide's arc ratio.
    penalty: float = knob(50.0, 0.0, 1e6)
    angle_deg: float = knob(31.0, 0.0, 60.0)
    min_area: float = knob(0.1, 0.0, 1.0)
    # A result may have at most this fraction of its triangles under 30 degrees.
    max_poor: float = knob(0.01, 0.0, 1.0)
    # Its boundary edges' summed arc-over-chord excess may grow by this much at most.
    arc_slack: float = knob(0.05, 0.0, 10.0)


@dataclass(frozen=True)
class FlipOptions(CheckedOptions):
    """Valence flips (:mod:`.valence_flips`)."""

    # Rounds at most.
    rounds: int = knob(10, 0, 100)
    # A flip may not raise its pair's largest MIPS energy past this (K = 2).
    valence_max_mips: float = knob(2.5, 2.0, 100.0)
    # Weight of boundary vertices' valence.
    boundary_weight: float = knob(2.0, 0.0, 100.0)


@dataclass(frozen=True)
class SlideOptions(CheckedOptions):
    """Boundary vertices slid along the input's boundary (:mod:`.boundary_slide`)."""

    # To the best of 2 x candidates + 1 positions step x L apart...
    step: float = knob(0.04, 0.001, 1.0)
    candidates: int = knob(4, 0, 100)
    # ... located among the segments at this many nearest boundary vertices ...
    nearest: int = knob(8, 1, 1000)
    # ... a slide walking over at most this many segments.
    max_segments: int = knob(64, 1, 10**6)
    # Each boundary edge stays within this range x L (or no further out than it was)...
    edge_range: tuple = knob((0.8, 1.2), 0.1, 4.0)
    # ... and the ratio of the boundary's arc length to an edge below this (or what it was).
    max_arc_ratio: float = knob(1.25, 1.0, 10.0)


@dataclass(frozen=True)
class SidewaysOptions(CheckedOptions):
    """Triangles laid sideways across thin limbs collapsed or split away (:mod:`.sideways`)."""

    # Every triangle a fix makes faces the surface with a cosine over this.
    fix_facing: float = knob(0.1, -1.0, 1.0)
    # A split is at the farthest input vertex among those within this x the mean edge length.
    tip_reach: float = knob(1.0, 0.1, 10.0)


@dataclass(frozen=True)
class TextureMeshOptions(CheckedOptions):
    """Every knob of the texture-mesh stage, by step."""

    remesh: RemeshOptions = stage(RemeshOptions)
    proxy: ProxyOptions = stage(ProxyOptions)
    boundary: BoundaryOptions = stage(BoundaryOptions)
    thin: ThinPartOptions = stage(ThinPartOptions)
    relax: RelaxOptions = stage(RelaxOptions)
    density: DensityOptions = stage(DensityOptions)
    spread: SpreadOptions = stage(SpreadOptions)
    flips: FlipOptions = stage(FlipOptions)
    slides: SlideOptions = stage(SlideOptions)
    sideways: SidewaysOptions = stage(SidewaysOptions)
