"""Model files (SDF/URDF/meshes/scenes), addressed as package://groundplan/...."""
