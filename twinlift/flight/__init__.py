"""Flying a mission: the fixed-step schemes (twinlift.flight.integrators), the compiled
closed-loop step (simulate), the trims (trim: the twin-lift system; trim_single: one
UH-60A), the paper's settling method (settle), the mission from its file to a flight
(mission), the chunk loop (fly), its run-time checks (monitor) and the result (run)."""
