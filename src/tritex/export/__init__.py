"""Writers of output files: glTF, OBJ, PLY."""
