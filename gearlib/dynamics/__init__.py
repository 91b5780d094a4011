"""The 12-DOF bending-torsion model, its RK4 engine, natural modes, the specimens' variations and the signal file of a simulation."""
