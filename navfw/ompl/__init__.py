"""navfw's bridge to OMPL, one concern a module.

discovery (import, planner classes, their setters), seeding (navfw seed -> OMPL seed),
logbridge (OMPL's log into Python logging), callbacks (validity, motion validator, terrain
objective), query (a Problem as SpaceInformation + ProblemDefinition, the stop condition),
readout (paths and planner graphs back into navfw values). OMPL itself is imported only inside
functions, so importing any of these (as `navfw list` does) costs nothing.
"""
