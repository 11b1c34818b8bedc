"""The air: the atmosphere (steady wind with shear, discrete gusts, Dryden turbulence;
twinlift.air.atmosphere, numpy and scipy only) and the air each body meets over a mission,
sampled before the flight at the nominal points (twinlift.air.points)."""
