"""The cut (shared/DESIGN.md section 1, steps 3-4): texture vertices inserted into the input,
geodesic edges traced between them, input faces split along them, patches labelled."""
