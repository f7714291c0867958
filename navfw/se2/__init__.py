"""SE(2) planning on grids: Dubins and Reeds-Shepp curves, footprint cell masks, and the compiled
search core shared by the `hybrid-astar` and `lattice` planners."""
