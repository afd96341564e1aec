"""Per-patch UV maps onto the equilateral tile (shared/DESIGN.md section 1, step 5): sides by arc
length or conformally, interiors harmonic or geodesic, boundary patches free, MIPS refinement."""
