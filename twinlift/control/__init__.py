"""The controller and its inputs: the paper's outer loop (feedback linearization, Eqs.
50-58; twinlift.control.feedback), the SAS of Eq. 44 (sas) and its gains (sas_gains), the
mission's gains and the control law's parameter vector (gains), the command trajectories
(commands, Eqs. 60-62) and the routes that make them (routes)."""
