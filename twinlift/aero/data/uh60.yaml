# UH-60A aerodynamic and control data for twinlift.aero.uh60 (model: docs/uh60.md).
#
# Model: NASA TM-84281 (Talbot, Tinling, Decker & Chen 1982) generic single-main-rotor helicopter with
# the UH-60A data and modifications of NASA TM-85890 (Hilbert 1984), quasi-steady main-rotor flapping.
# Neither report could be read in full; numbers come from the transcriptions named in each source:
#   [DDRL-T] coasho/DecisionDRLTest aircraft/uh60/uh60.toml (TM-85890 Tables 1-4, Figs. 10-11)
#   [DDRL-H] coasho/DecisionDRLTest tools/hangar/hangar/rotorcraft/heli.py (TM-85890 pp. 2-3
#            fuselage regressions, TM-84281 App. E surfaces, Figs. 10-11 equations)
#   [JGH]    terragord7/J-GenHel H60_constants.jl, stabSched.jl (GenHel UH-60 data, NASA CR-166309)
#   [GAL]    celikgo/galata examples/uh60-reference-component/reference-aircraft.json
#   [PAPER]  Prasad, Mittal & Schrage (J. Guidance, Control, and Dynamics; clean tables in docs/reference/paper-notes.md)
#   [REF]    docs/reference/uh60-model.md (section numbers given)
# Each value was re-read in [DDRL-T], [DDRL-H] or [JGH] when this file was written (docs/uh60.md section 8).
#
# Units are those of the name: internal units (ft, slug, s, lb, rad) unless the name ends in
# _deg (degrees), _in (inches: airframe stations/butt/water lines, stick inches), _kt (knots),
# _pct (percent). Airframe coordinates: STA + aft, BL + right, WL + up (in).
# Every key can be overridden: uh60.load_params({"rho": 0.0020}) or `twinlift-trim --set rho=0.0020`.
# An entry marked `option: true` is a model option (0 or 1): it chooses between equations, so its
# value is part of a plant's structure (twinlift.vocabulary.model_options; twinlift.model.structure).

# ---------------------------------------------------------------- atmosphere, gravity, mass
rho:            {value: 0.002377, unit: slug/ft^3, source: "ISA sea level (TM-85890 Table 4 conditions not transcribed; [REF] 6)"}
g:              {value: 32.174, unit: ft/s^2, source: "standard gravity ([PAPER] notes)"}
weight:         {value: 16400.0, unit: lb, source: "TM-85890 Table 1 gross weight via [DDRL-T] [mass] weight_lb; [GAL]"}
Ixx:            {value: 5629.0, unit: slug ft^2, source: "TM-85890 Table 1 via [DDRL-T] [mass] (not used by the aerodynamics)"}
Iyy:            {value: 40000.0, unit: slug ft^2, source: "TM-85890 Table 1 via [DDRL-T] [mass] (not used by the aerodynamics)"}
Izz:            {value: 37200.0, unit: slug ft^2, source: "TM-85890 Table 1 via [DDRL-T] [mass] (not used by the aerodynamics)"}
Ixz:            {value: 1670.0, unit: slug ft^2, source: "TM-85890 Table 1 via [DDRL-T] [mass]; product of inertia int(x z dm), x fwd z down (not used by the aerodynamics)"}
cg_sta_in:      {value: 360.4, unit: in, source: "TM-85890 Table 1 via [DDRL-T] [mass] cg_in"}
cg_bl_in:       {value: 0.0, unit: in, source: "TM-85890 Table 1 via [DDRL-T] [mass] cg_in"}
cg_wl_in:       {value: 247.2, unit: in, source: "TM-85890 Table 1 via [DDRL-T] [mass] cg_in"}

# ---------------------------------------------------------------- main rotor ([REF] 2, 6)
mr_radius:      {value: 26.83, unit: ft, source: "TM-85890 Table 1 via [DDRL-T] [rotor.main]; [GAL]; [JGH] R"}
mr_blades:      {value: 4.0, unit: "-", source: "TM-85890 Table 1 via [DDRL-T]; [GAL]"}
mr_chord:       {value: 1.73, unit: ft, source: "TM-85890 Table 1 via [DDRL-T]; [GAL]; [JGH] CHORDT (solidity b c/(pi R) = 0.08210 = [GAL] sigma)"}
mr_omega:       {value: 27.0, unit: rad/s, source: "TM-85890 Table 1 via [DDRL-T] (rpm 257.83); [JGH] OMEGA"}
mr_lift_slope:  {value: 5.73, unit: 1/rad, source: "TM-85890 Table 1 via [DDRL-T] lift_slope"}
mr_twist_deg:   {value: -18.0, unit: deg, source: "TM-85890 Table 1 via [DDRL-T] twist_deg (-0.3142 rad, linear, tip minus root; [REF] 1.5, 9.3)"}
mr_hinge_offset: {value: 1.25, unit: ft, source: "TM-85890 Table 1 via [DDRL-T] hinge_offset_ft; [JGH] HOFFSET"}
mr_lock:        {value: 8.1936, unit: "-", source: "TM-85890 Table 1 via [DDRL-T] lock (at rho_lock_ref; gives I_beta = 1490 slug ft^2)"}
rho_lock_ref:   {value: 0.002377, unit: slug/ft^3, source: "engineering choice: density at which the Lock numbers are taken to be quoted (sea level; TM-85890 states I_beta, not seen); I_beta = rho_lock_ref a c R^4 / gamma"}
mr_s_beta:      {value: 86.7, unit: slug ft, source: "[JGH] MBETA (GenHel blade first mass moment; not found in TM-85890 transcriptions, [REF] 6)"}
mr_k_beta:      {value: 0.0, unit: ft lb/rad, source: "articulated rotor, no flap spring ([JGH] KFLAP = 0)"}
mr_delta3_deg:  {value: 0.0, unit: deg, source: "[JGH] DELTA3 = 0.0"}
mr_hub_sta_in:  {value: 341.2, unit: in, source: "TM-85890 Table 1 via [DDRL-T] hub_in; [JGH] FSMR 341.25"}
mr_hub_bl_in:   {value: 0.0, unit: in, source: "TM-85890 Table 1 via [DDRL-T] hub_in"}
mr_hub_wl_in:   {value: 315.0, unit: in, source: "TM-85890 Table 1 via [DDRL-T] hub_in; [JGH] WLMR"}
mr_shaft_tilt_deg: {value: 3.0, unit: deg, source: "TM-85890 Table 1 via [DDRL-T] mast_tilt_deg (forward); [JGH] ITHSH = -3 (its sign)"}
mr_delta0:      {value: 0.009, unit: "-", source: "TM-84281 p. 20 profile drag delta = 0.009 + 0.3 (6 C_T / a sigma)^2 ([REF] 2.5, OCR)"}
mr_delta2:      {value: 0.3, unit: "-", source: "TM-84281 p. 20 ([REF] 2.5, OCR)"}
mr_blade_weight_coning: {value: 1.0, unit: "-", source: "engineering choice: 1 includes the blade-weight term -S_beta g/(I_beta Omega^2) in the coning equation (physical; -0.14 deg; in Fsessini/hermes, not confirmed in TM-84281, [REF] 2.2); 0 removes it"}

mr_inflow_gradient: {value: 0.0, unit: "-", option: true, source: "option (issue 17; docs/uh60.md 11.6): 1 = the main rotor's induced inflow has the steady first harmonic of Pitt-Peters driven by the thrust, lambda_0 + x (lambda_1s sin psi + lambda_1c cos psi) with (lambda_1c, lambda_1s) = (15 pi/32) lambda_0 (mu_x, -mu_y)/(V_T + |lambda|), i.e. Glauert's (15 pi/32) tan(chi/2) lambda_0 along the flight direction, more inflow at the rear (Pitt and Peters, Vertica 5, 1981: the steady state lambda = L V^-1 (C_T, 0, 0) of the V L^-1 form, L31 = (15 pi/64) tan(chi/2), L11 = 1/2; the same L in Peters, JAHS 54, 2009, Eq. 10, and [JGH] GenHel.jl); the C_L, C_M forcing left out unless mr_inflow_moments = 1; zero in hover. 0 = uniform inflow (TM-84281)"}
mr_inflow_moments: {value: 0.0, unit: "-", option: true, source: "option (issue 30; docs/uh60.md 11.7), with mr_inflow_gradient = 1: the steady inflow harmonics are those of Pitt-Peters with its aerodynamic moment forcing, nu = L V^-1 (C_T, -C_L, -C_M) (C_L, C_M the roll and pitch moments of the disk loading about the hub centre; Pitt and Peters, Vertica 5, 1981; Peters and HaQuang, JAHS 33(4), 1988; [JGH] GenHel.jl forces with (C_T, -C_L, -C_M)): the rest state of system.rotor_model: dynamic, whose trim and controller design model use it whatever this entry says. Nonzero in hover wherever the hub carries a moment (hinge offset). 0 = thrust forcing only"}
mr_tip_loss:    {value: 1.0, unit: "-", source: "option (issue 17; docs/uh60.md 11): tip-loss factor B, lift (thrust, flap moment, hub shear, induced drag) integrated from the hinge to B R, profile drag to the tip (Leishman, Principles of Helicopter Aerodynamics, tip-loss section: B = 0.95-0.98, lift outboard of B R lost; JSBSim FGRotor.cpp thrust with B, profile torque without). 1 = no tip loss (TM-84281 form, [DDRL-T] tip_loss = 1.0). Candidates: 0.973 = 1 - sqrt(2 C_T)/b at C_T = 0.00581 (Prandtl-type estimate, attribution unverified); 0.97 (marek-cel/mscsim data/fdm/uh60/uh60_fdm.xml main rotor)"}
mr_kappa:       {value: 1.0, unit: "-", source: "option (issue 17; docs/uh60.md 11): induced-power factor kappa of the main rotor (how it enters: kappa_in_inflow). 1 = ideal uniform inflow (TM-84281, Fsessini/hermes k_ind = 1, [REF] 2.6). Candidates: 1.15 (Leishman kappa > 1 for nonuniform inflow; 1.15 the usual default, e.g. the zBET solver K_IND; gpkit rotor model k_i = 1.1)"}
# ---------------------------------------------------------------- tail rotor ([REF] 3, 6)
tr_radius:      {value: 5.5, unit: ft, source: "TM-85890 Table 1 via [DDRL-T] [rotor.tail]; [JGH] RTR"}
tr_blades:      {value: 4.0, unit: "-", source: "TM-85890 Table 1 via [DDRL-T]"}
tr_solidity:    {value: 0.1875, unit: "-", source: "TM-85890 Table 1 via [DDRL-T] (chord 0.810 ft = [JGH] CHRDTR 0.81)"}
tr_omega:       {value: 124.62, unit: rad/s, source: "TM-85890 Table 3 via [DDRL-T] (1190 rpm); [JGH] OmegaTR"}
tr_lift_slope:  {value: 5.73, unit: 1/rad, source: "TM-85890 Table 1 via [DDRL-T]; [JGH] a0TR"}
tr_twist_deg:   {value: -18.0, unit: deg, source: "TM-85890 Table 1 via [DDRL-T] (GenHel -17.2, [JGH] twistTR)"}
tr_lock:        {value: 3.3783, unit: "-", source: "TM-85890 Table 1 via [DDRL-T] lock (I_beta 2.99 slug ft^2 at rho_lock_ref; GenHel 3.10)"}
tr_delta3_deg:  {value: 35.0, unit: deg, source: "[JGH] TD3TR = tan(delta3) = 0.7002 (TM-85890 value not seen, [REF] 6)"}
tr_cant_deg:    {value: 20.0, unit: deg, source: "TM-85890 p. 3-6 via [DDRL-T] cant_deg (thrust right and up); [JGH] CantTR"}
tr_hub_sta_in:  {value: 732.0, unit: in, source: "TM-85890 Table 1 via [DDRL-T] hub_in; [JGH] FSTR"}
tr_hub_bl_in:   {value: 0.0, unit: in, source: "TM-85890 via [DDRL-T] (canted shaft crossing the plane of symmetry; [JGH] BLTR = -14)"}
tr_hub_wl_in:   {value: 324.7, unit: in, source: "TM-85890 Table 1 via [DDRL-T] hub_in; [JGH] WLTR"}
tr_coning_option: {value: 0.0, unit: "-", option: true, source: "engineering choice: 0 = option P, coning fixed at tr_precone_deg (paper Eq. 40 carries only a1TR, b1TR; reproduces paper Table 2, [REF] 3.2, 8.3); 1 = option C, quasi-steady coning with delta3 coupling"}
tr_precone_deg: {value: 0.0, unit: deg, source: "engineering choice for option P: no precone (Fsessini/hermes a0 = AOP; UH-60 value not found)"}
tr_delta0:      {value: 0.009, unit: "-", source: "TM-84281 p. 20 profile-drag law, applied to the tail rotor as to the main rotor ([REF] 3.2)"}
tr_delta2:      {value: 0.3, unit: "-", source: "TM-84281 p. 20 ([REF] 3.2)"}

tr_tip_loss:    {value: 1.0, unit: "-", source: "option (issue 17): tail-rotor tip-loss factor B (as mr_tip_loss). 1 = none ([DDRL-T] 1.0). Candidates: 0.92 ([JGH] BTLTR, GenHel Bailey coefficients; marek-cel/mscsim uh60_fdm.xml tail tip_losses 0.92); 0.964 = 1 - sqrt(2 C_T,TR)/b at C_T,TR = 0.0101 (Prandtl-type estimate)"}
tr_kappa:       {value: 1.0, unit: "-", source: "option (issue 17): tail-rotor induced-power factor (as mr_kappa). 1 = ideal. Candidate 1.15 (textbook default; not a UH-60 value)"}
kappa_in_inflow: {value: 1.0, unit: "-", option: true, source: "option (issue 17): 1 = the induced velocity is kappa times Glauert's momentum value for the same thrust, lambda_i = kappa lambda_i,Glauert (v_i = kappa sqrt(T/2 rho A) in hover; the usual definition P_i = kappa T v_i,ideal, Leishman; the blade-element induced power then grows by kappa, and so do collective and the downwash at fuselage and tail; GenHel's uniform inflow has a factor k_ct = 1 on C_T, NASA CR-166309 p. 5.1-49 via marek-cel/mscsim uh60_MainRotor.cpp); 0 = kappa only adds the torque (kappa - 1) T v_i / Omega (power-method practice, heli-air.net 'calculate main rotor downwash': P_i = k_i T v_i), trim aerodynamics unchanged. No effect while mr_kappa = tr_kappa = 1"}
tr_coning_deg_per_lb: {value: 0.0, unit: deg/lb, source: "option (issue 17): with option P (tr_coning_option = 0), tail-rotor coning a0TR = tr_precone_deg + k T_TR (T_TR the rotor's own thrust, before any fin blockage; solved exactly with the inflow), which through delta-3 lowers the blade pitch by tan(delta3) k T_TR (GenHel: THETTR = THETTRC - TTR DELTTR TD3TR + BIASTR, [JGH] GenHel.jl; DELTTR = 0.001455 deg/lb, [JGH] H60_constants.jl). 0 = off"}
tr_blockage:    {value: 1.0, unit: "-", source: "option (issue 17): fin blockage of the tail-rotor thrust, T_net = k_bl T with k_bl = b + (1 - b)(V/V_b)^2 below V_b, 1 above, V = sqrt(u^2 + w^2) of the c.g. velocity relative to the air at the tail rotor (GenHel BLKTR, [JGH] GenHel.jl; BVTTR = 0.9 in [JGH] H60_constants.jl; not in TM-84281/85890, [REF] 3.3). Torque and inflow from the unblocked thrust, as GenHel. 1 = none. Use this or vf_k_tr = 1, not both ([REF] 3.3)"}
tr_blockage_kt: {value: 30.0, unit: kt, source: "[JGH] VBVTTR = 30 kt: speed at which the fin blockage has vanished"}
# ---------------------------------------------------------------- fuselage ([REF] 4)
fus_sta_in:     {value: 345.5, unit: in, source: "TM-85890 fuselage reference point via [DDRL-T] fuselage_ref_in; [JGH] FSfus"}
fus_bl_in:      {value: 0.0, unit: in, source: "[JGH] BLfus"}
fus_wl_in:      {value: 234.0, unit: in, source: "TM-85890 via [DDRL-T] fuselage_ref_in; [JGH] WLfus"}
fus_k_downwash: {value: 1.12, unit: "-", source: "engineering choice: GenHel fuselage interference factor k_zf = 1.12 ([JGH] AeroInteraction.mat via [REF] 4.5(b), 5.6), used at all speeds as in [REF] 8.3; TM-85890 downwash model not documented"}
# Regressions of TM-85890 pp. 2-3 ([DDRL-H] _FUSELAGE_85890), per unit dynamic pressure:
# forces ft^2, moments ft^3; alpha = angle of attack, psi = psi_W = -sideslip; trigonometric
# arguments in rad, polynomial terms in degrees (coefficient units say so).
fus_D_sinsq_a:  {value: 90.0555, unit: ft^2, source: "TM-85890 p. 2 drag via [DDRL-H]: coefficient of sin^2(alpha)"}
fus_D_cos_a:    {value: -41.5604, unit: ft^2, source: "TM-85890 p. 2 drag via [DDRL-H]: cos(alpha)"}
fus_D_cos4p:    {value: 2.94684, unit: ft^2, source: "TM-85890 p. 2 drag via [DDRL-H]: cos(4 psi)"}
fus_D_cos2p:    {value: -103.141, unit: ft^2, source: "TM-85890 p. 2 drag via [DDRL-H]: cos(2 psi)"}
fus_D_p4:       {value: -0.535350e-6, unit: ft^2/deg^4, source: "TM-85890 p. 2 drag via [DDRL-H]: psi_deg^4"}
fus_D_0:        {value: 160.2049, unit: ft^2, source: "TM-85890 p. 2 drag via [DDRL-H]: constant"}
fus_L_sin_a:    {value: 29.3616, unit: ft^2, source: "TM-85890 p. 2 lift via [DDRL-H]: sin(alpha)"}
fus_L_sin2a:    {value: 43.4680, unit: ft^2, source: "TM-85890 p. 2 lift via [DDRL-H]: sin(2 alpha)"}
fus_L_sinsq_a:  {value: -81.8924, unit: ft^2, source: "TM-85890 p. 2 lift via [DDRL-H]: sin^2(alpha)"}
fus_L_cos_a:    {value: -84.1469, unit: ft^2, source: "TM-85890 p. 2 lift via [DDRL-H]: cos(alpha)"}
fus_L_p:        {value: -0.0821406, unit: ft^2/deg, source: "TM-85890 p. 2 lift via [DDRL-H]: psi_deg"}
fus_L_sin4p:    {value: 3.00102, unit: ft^2, source: "TM-85890 p. 2 lift via [DDRL-H]: sin(4 psi)"}
fus_L_p2:       {value: 0.0323477, unit: ft^2/deg^2, source: "TM-85890 p. 2 lift via [DDRL-H]: psi_deg^2"}
fus_L_0:        {value: 85.3496, unit: ft^2, source: "TM-85890 p. 2 lift via [DDRL-H]: constant"}
fus_Y_sin_p:    {value: 35.3999, unit: ft^2, source: "TM-85890 p. 2 side force via [DDRL-H]: sin(psi)"}
fus_Y_sin2p:    {value: 71.8019, unit: ft^2, source: "TM-85890 p. 2 side force via [DDRL-H]: sin(2 psi)"}
fus_Y_sin4p:    {value: -8.04823, unit: ft^2, source: "TM-85890 p. 2 side force via [DDRL-H]: sin(4 psi)"}
fus_M_a:        {value: 2.37925, unit: ft^3/deg, source: "TM-85890 p. 3 pitching moment via [DDRL-H]: alpha_deg"}
fus_M_sin2a:    {value: 728.026, unit: ft^3, source: "TM-85890 p. 3 pitching moment via [DDRL-H]: sin(2 alpha)"}
fus_M_sinsq_a:  {value: 426.760, unit: ft^3, source: "TM-85890 p. 3 pitching moment via [DDRL-H]: sin^2(alpha)"}
fus_M_cos_a:    {value: 348.072, unit: ft^3, source: "TM-85890 p. 3 pitching moment via [DDRL-H]: cos(alpha)"}
fus_M_cos3p:    {value: -510.581, unit: ft^3, source: "TM-85890 p. 3 pitching moment via [DDRL-H]: cos^3(psi)"}
fus_M_0:        {value: 56.111, unit: ft^3, source: "TM-85890 p. 3 pitching moment via [DDRL-H]: constant"}
fus_l_lo_deg:   {value: 10.0, unit: deg, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: zero for |psi| <= 10 deg"}
fus_l_mid_deg:  {value: 25.0, unit: deg, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: middle branch to |psi| = 25 deg"}
fus_l_mid_cos4: {value: 455.707, unit: ft^3, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: middle branch, sgn(psi) cos^4(psi)"}
fus_l_mid_0:    {value: -428.639, unit: ft^3, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: middle branch, sgn(psi) constant"}
fus_l_hi_sin_p: {value: 614.797, unit: ft^3, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: outer branch, sin(psi)"}
fus_l_hi_cos4p: {value: -47.7213, unit: ft^3, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: outer branch, sgn(psi) cos(4 psi)"}
fus_l_hi_cos3:  {value: -290.504, unit: ft^3, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: outer branch, sgn(psi) cos^3(psi)"}
fus_l_hi_cos4:  {value: 735.507, unit: ft^3, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: outer branch, sgn(psi) cos^4(psi)"}
fus_l_hi_0:     {value: -669.266, unit: ft^3, source: "TM-85890 p. 3 rolling moment via [DDRL-H]: outer branch, sgn(psi) constant"}
fus_N_lo_deg:   {value: 20.0, unit: deg, source: "TM-85890 p. 3 yawing moment via [DDRL-H]: inner branch to |psi| = 20 deg"}
fus_N_lo_sin2p: {value: -278.133, unit: ft^3, source: "TM-85890 p. 3 yawing moment via [DDRL-H]: inner branch, sin(2 psi)"}
fus_N_lo_sin4p: {value: 422.644, unit: ft^3, source: "TM-85890 p. 3 yawing moment via [DDRL-H]: inner branch, sin(4 psi)"}
fus_N_lo_0:     {value: -1.83172, unit: ft^3, source: "TM-85890 p. 3 yawing moment via [DDRL-H]: inner branch, constant"}
fus_N_hi_sin2p: {value: 220.0, unit: ft^3, source: "TM-85890 p. 3 yawing moment via [DDRL-H]: outer branch, sin(2 psi)"}
fus_N_hi_cos4:  {value: 671.0, unit: ft^3, source: "TM-85890 p. 3 yawing moment via [DDRL-H]: outer branch, sgn(psi) cos^4(psi)"}
fus_N_hi_0:     {value: -429.0, unit: ft^3, source: "TM-85890 p. 3 yawing moment via [DDRL-H]: outer branch, sgn(psi) constant"}

# ---------------------------------------------------------------- empennage ([REF] 5)
hs_sta_in:      {value: 700.4, unit: in, source: "TM-85890 via [DDRL-T] [airframe] horizontal (GenHel 700.0, [JGH] FSTAIL)"}
hs_bl_in:       {value: 0.0, unit: in, source: "[DDRL-T]; [JGH] BLTAIL"}
hs_wl_in:       {value: 244.0, unit: in, source: "TM-85890 via [DDRL-T]; [JGH] WLTAIL"}
hs_area:        {value: 45.0, unit: ft^2, source: "TM-85890 via [DDRL-T]; [JGH] STAIL"}
hs_aspect:      {value: 4.6, unit: "-", source: "TM-85890 via [DDRL-T]"}
hs_sweep_deg:   {value: 0.0, unit: deg, source: "[DDRL-T] (no sweep given for the stabilator)"}
hs_cl_max:      {value: 1.03, unit: "-", source: "TM-85890 via [DDRL-T]; maximum of [JGH] CLTAIL"}
hs_eta:         {value: 0.4, unit: "-", source: "TM-85890 via [DDRL-T] q_ratio (origin not stated, [REF] 9.2); used at all speeds as in [REF] 8.3"}
hs_k_mr:        {value: 1.8, unit: "-", source: "TM-85890 via [DDRL-T] rotor_wash: main-rotor downwash at the stabilator = k v_i inside the wake column ([DDRL-H] _wake)"}
vf_sta_in:      {value: 695.0, unit: in, source: "TM-85890 via [DDRL-T] [airframe] fin; [JGH] FSTAIL"}
vf_bl_in:       {value: 0.0, unit: in, source: "[DDRL-T]; [JGH] BLTAIL"}
vf_wl_in:       {value: 273.0, unit: in, source: "TM-85890 via [DDRL-T]; [JGH] WLTAIL"}
vf_area:        {value: 32.3, unit: ft^2, source: "TM-85890 via [DDRL-T]; [JGH] STAIL"}
vf_aspect:      {value: 1.92, unit: "-", source: "TM-85890 via [DDRL-T]"}
vf_sweep_deg:   {value: 41.0, unit: deg, source: "TM-85890 via [DDRL-T] sweep_rad 0.7156"}
vf_cl_max:      {value: 0.89, unit: "-", source: "TM-85890 via [DDRL-T]; maximum of [JGH] CLTAIL fin row"}
vf_eta:         {value: 0.651, unit: "-", source: "TM-85890 via [DDRL-T] q_ratio (origin not stated); all speeds"}
vf_k_tr:        {value: 0.0, unit: "-", source: "engineering choice: 0 = no tail-rotor wash on the fin. The paper (Prasad et al., Trim section) lists the UH-60 modifications it took from TM-85890 (fuselage regressions, canted tail rotor, variable-incidence stabilator); a tail-rotor/fin interaction is not among them, and with it off the twin-lift trim matches the paper's Table 2 in every entry (docs/twinlift_trim.md). 1 = [DDRL-T] tail_rotor_wash: fin lateral velocity gains k cos(cant) v_iTR ([DDRL-H] _surface); GenHel models the same effect as a thrust blockage ([REF] 3.3)"}
vf_k_mr:        {value: 1.0, unit: "-", source: "[DDRL-H] _surface: main-rotor downwash on the fin, factor 1, inside the wake column"}
wake_edge:      {value: 2.0, unit: ft, source: "[DDRL-H] _wake: linear edge width of the main-rotor wake column"}
wake_far_field: {value: 1.0, unit: "-", option: true, source: "engineering choice (docs/uh60.md 5): 1 = the main-rotor downwash at a tail surface persists once the skewed wake reaches it (GenHel k_zt ~ 1.8-2.1 for wake skew 20-80 deg, [JGH] AeroInteraction.mat via [REF] 5.6; reproduces TM-85890 Table 4 pitch attitudes, [REF] 8.3); 0 = [DDRL-H] _wake column, downwash vanishes again when the column is blown past the surface"}
wake_lambda_min: {value: 0.002, unit: "-", source: "[DDRL-H] wake-tan-chi: floor of |lambda| in tan(chi) = mu_x/|lambda| (smoothed here as sqrt(lambda^2 + floor^2))"}
emp_resolution: {value: 1.0, unit: "-", option: true, source: "engineering choice ([REF] 5.4 recommendation): 1 = lift normal and drag along the local wind (angle without incidence); 0 = the sources' resolution with the incidence-including angle ([DDRL-H], Fsessini/hermes)"}
tail_wake_model: {value: 0.0, unit: "-", option: true, source: "option (issue 17; docs/uh60.md 11): main-rotor wake at the stabilator and fin. 0 = skewed wake column times hs_k_mr, vf_k_mr (wake_factor; [DDRL-H] _wake with wake_far_field); 1 = GenHel interference factors as a function of wake skew chi = atan2(mu_x, |lambda|) + a1 (deg, clipped to [0, 100]) and longitudinal flapping a1 (deg, clipped to [-6, 6]), bilinear in the tables tail_kzt_*, tail_kxt_*: air velocity at both surfaces (-k_xt v_i, 0, k_zt v_i), body axes ([JGH] GenHel.jl rotor_if[3:4], the same for stabilator and fin); dynamic-pressure ratios hs_eta, vf_eta kept"}
tail_kxt_a1_m6_chi000:       {value: 0.0, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 0 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi010:       {value: -0.2, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 10 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi020:       {value: 0.05, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 20 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi030:       {value: 0.3, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 30 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi040:       {value: 0.54, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 40 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi050:       {value: 0.8, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 50 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi060:       {value: 1.04, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 60 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi070:       {value: 1.3, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 70 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi080:       {value: 1.55, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 80 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi090:       {value: 0.8, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 90 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_m6_chi100:       {value: 0.0, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = -6 deg, chi = 100 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi000:        {value: -0.4, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 0 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi010:        {value: -0.6, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 10 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi020:        {value: -0.2, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 20 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi030:        {value: 0.12, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 30 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi040:        {value: 0.36, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 40 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi050:        {value: 0.6, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 50 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi060:        {value: 0.83, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 60 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi070:        {value: 1.06, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 70 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi080:        {value: 1.3, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 80 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi090:        {value: 0.66, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 90 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_0_chi100:        {value: 0.0, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 0 deg, chi = 100 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi000:       {value: -0.56, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 0 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi010:       {value: -0.8, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 10 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi020:       {value: -0.74, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 20 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi030:       {value: -0.32, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 30 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi040:       {value: 0.04, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 40 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi050:       {value: 0.32, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 50 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi060:       {value: 0.6, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 60 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi070:       {value: 0.86, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 70 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi080:       {value: 1.12, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 80 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi090:       {value: 0.54, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 90 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kxt_a1_p6_chi100:       {value: 0.0, unit: "-", source: "GenHel tail aft velocity (+ aft) factor k_xt at a1 = 6 deg, chi = 100 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi000:       {value: -0.13, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 0 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi010:       {value: 0.8, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 10 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi020:       {value: 1.8, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 20 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi030:       {value: 1.82, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 30 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi040:       {value: 1.86, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 40 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi050:       {value: 1.88, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 50 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi060:       {value: 1.91, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 60 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi070:       {value: 1.94, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 70 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi080:       {value: 1.69, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 80 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi090:       {value: 1.42, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 90 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_m6_chi100:       {value: 1.14, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = -6 deg, chi = 100 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi000:        {value: 0.4, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 0 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi010:        {value: 0.94, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 10 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi020:        {value: 1.84, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 20 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi030:        {value: 1.91, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 30 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi040:        {value: 1.98, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 40 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi050:        {value: 2.04, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 50 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi060:        {value: 2.08, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 60 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi070:        {value: 2.14, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 70 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi080:        {value: 1.89, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 80 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi090:        {value: 1.62, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 90 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_0_chi100:        {value: 1.35, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 0 deg, chi = 100 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi000:       {value: 0.78, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 0 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi010:       {value: 1.36, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 10 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi020:       {value: 1.91, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 20 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi030:       {value: 1.98, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 30 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi040:       {value: 2.06, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 40 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi050:       {value: 2.14, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 50 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi060:       {value: 2.21, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 60 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi070:       {value: 2.28, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 70 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi080:       {value: 2.16, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 80 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi090:       {value: 1.96, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 90 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
tail_kzt_a1_p6_chi100:       {value: 1.56, unit: "-", source: "GenHel tail downwash (+ down) factor k_zt at a1 = 6 deg, chi = 100 deg (times v_i), [JGH] AeroInteraction.mat via [REF] 5.6 (binary file, values as quoted there, not re-read)"}
# TM-84281 Appendix E surface model through 360 deg ([REF] 5.3; [DDRL-H] _surface, identical in Fsessini/hermes)
emp_alpha_stall_max: {value: 0.785398, unit: rad, source: "TM-84281 App. E via [DDRL-H]: stall angle at most pi/4"}
emp_stall_ratio: {value: 1.2, unit: "-", source: "TM-84281 App. E via [DDRL-H]: alpha_1 = 1.2 alpha_s"}
emp_poststall:  {value: 0.8, unit: "-", source: "TM-84281 App. E via [DDRL-H]: post-stall C_L = 0.8 C_Lmax (1 - ...)"}
emp_reverse:    {value: 0.8, unit: "-", source: "TM-84281 App. E via [DDRL-H]: reversed-flow C_L factor -0.8"}
emp_cd0:        {value: 0.009, unit: "-", source: "TM-84281 App. E via [DDRL-H]: C_D = 0.009 + 0.11 alpha^2 below 0.35 rad"}
emp_cd2:        {value: 0.11, unit: 1/rad^2, source: "TM-84281 App. E via [DDRL-H]"}
emp_cd_break:   {value: 0.35, unit: rad, source: "TM-84281 App. E via [DDRL-H] (C_D jumps 0.022 -> 0.319 here; [REF] 5.3 caution)"}
emp_cd_hi0:     {value: -0.1254, unit: "-", source: "TM-84281 App. E via [DDRL-H]: C_D above the break, constant"}
emp_cd_hi1:     {value: 0.9415, unit: 1/rad, source: "TM-84281 App. E via [DDRL-H]: above the break, alpha"}
emp_cd_hi2:     {value: 0.977525, unit: "-", source: "TM-84281 App. E via [DDRL-H]: above the break, sin^2(alpha)"}
emp_oswald:     {value: 0.8, unit: "-", source: "TM-84281 App. E via [DDRL-H]: induced drag C_L^2/(0.8 pi A)"}

# GenHel's stabilator tables (hs_surface_tables = 1)
hs_surface_tables: {value: 0.0, unit: "-", option: true, source: "option (issue 17; docs/uh60.md 11.9): the stabilator's lift and drag coefficients. 0 = TM-84281 Appendix E through 360 deg (emp_* above; its C_D jumps at 0.35 rad, [REF] 5.3 caution); 1 = GenHel's UH-60 stabilator tables hs_tab_cl_*, hs_tab_cd_* against the angle of attack (deg, incidence included), piecewise linear, held at the +-90 deg values beyond ([JGH] H60_constants.jl CLTAIL[1,:], CDTAIL[1,:], ALTAIL; GenHel.jl table_lookup; [REF] 5.7), no spanwise-flow correction; the fin keeps Appendix E"}
hs_tab_cl_m90:    {value: 0.0, unit: "-", source: "GenHel stabilator C_L at alpha = -90 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m80:    {value: -0.294, unit: "-", source: "GenHel stabilator C_L at alpha = -80 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m70:    {value: -0.558, unit: "-", source: "GenHel stabilator C_L at alpha = -70 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m60:    {value: -0.745, unit: "-", source: "GenHel stabilator C_L at alpha = -60 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m50:    {value: -0.847, unit: "-", source: "GenHel stabilator C_L at alpha = -50 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m40:    {value: -0.847, unit: "-", source: "GenHel stabilator C_L at alpha = -40 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m30:    {value: -0.97, unit: "-", source: "GenHel stabilator C_L at alpha = -30 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m25:    {value: -1.03, unit: "-", source: "GenHel stabilator C_L at alpha = -25 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m20:    {value: -1.03, unit: "-", source: "GenHel stabilator C_L at alpha = -20 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m15:    {value: -0.93, unit: "-", source: "GenHel stabilator C_L at alpha = -15 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m10:    {value: -0.71, unit: "-", source: "GenHel stabilator C_L at alpha = -10 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_m05:    {value: -0.356, unit: "-", source: "GenHel stabilator C_L at alpha = -5 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_00:     {value: 0.0, unit: "-", source: "GenHel stabilator C_L at alpha = 0 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p05:    {value: 0.356, unit: "-", source: "GenHel stabilator C_L at alpha = 5 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p10:    {value: 0.71, unit: "-", source: "GenHel stabilator C_L at alpha = 10 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p15:    {value: 0.93, unit: "-", source: "GenHel stabilator C_L at alpha = 15 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p20:    {value: 1.03, unit: "-", source: "GenHel stabilator C_L at alpha = 20 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p25:    {value: 1.03, unit: "-", source: "GenHel stabilator C_L at alpha = 25 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p30:    {value: 0.97, unit: "-", source: "GenHel stabilator C_L at alpha = 30 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p40:    {value: 0.847, unit: "-", source: "GenHel stabilator C_L at alpha = 40 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p50:    {value: 0.847, unit: "-", source: "GenHel stabilator C_L at alpha = 50 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p60:    {value: 0.745, unit: "-", source: "GenHel stabilator C_L at alpha = 60 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p70:    {value: 0.558, unit: "-", source: "GenHel stabilator C_L at alpha = 70 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p80:    {value: 0.294, unit: "-", source: "GenHel stabilator C_L at alpha = 80 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cl_p90:    {value: 0.0, unit: "-", source: "GenHel stabilator C_L at alpha = 90 deg, [JGH] H60_constants.jl CLTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m90:    {value: 1.2, unit: "-", source: "GenHel stabilator C_D at alpha = -90 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m80:    {value: 1.161, unit: "-", source: "GenHel stabilator C_D at alpha = -80 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m70:    {value: 1.05, unit: "-", source: "GenHel stabilator C_D at alpha = -70 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m60:    {value: 0.888, unit: "-", source: "GenHel stabilator C_D at alpha = -60 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m50:    {value: 0.702, unit: "-", source: "GenHel stabilator C_D at alpha = -50 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m40:    {value: 0.531, unit: "-", source: "GenHel stabilator C_D at alpha = -40 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m30:    {value: 0.43, unit: "-", source: "GenHel stabilator C_D at alpha = -30 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m25:    {value: 0.37, unit: "-", source: "GenHel stabilator C_D at alpha = -25 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m20:    {value: 0.36, unit: "-", source: "GenHel stabilator C_D at alpha = -20 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m15:    {value: 0.19, unit: "-", source: "GenHel stabilator C_D at alpha = -15 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m10:    {value: 0.04, unit: "-", source: "GenHel stabilator C_D at alpha = -10 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_m05:    {value: 0.022, unit: "-", source: "GenHel stabilator C_D at alpha = -5 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_00:     {value: 0.01, unit: "-", source: "GenHel stabilator C_D at alpha = 0 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p05:    {value: 0.022, unit: "-", source: "GenHel stabilator C_D at alpha = 5 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p10:    {value: 0.04, unit: "-", source: "GenHel stabilator C_D at alpha = 10 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p15:    {value: 0.19, unit: "-", source: "GenHel stabilator C_D at alpha = 15 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p20:    {value: 0.36, unit: "-", source: "GenHel stabilator C_D at alpha = 20 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p25:    {value: 0.37, unit: "-", source: "GenHel stabilator C_D at alpha = 25 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p30:    {value: 0.43, unit: "-", source: "GenHel stabilator C_D at alpha = 30 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p40:    {value: 0.531, unit: "-", source: "GenHel stabilator C_D at alpha = 40 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p50:    {value: 0.702, unit: "-", source: "GenHel stabilator C_D at alpha = 50 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p60:    {value: 0.888, unit: "-", source: "GenHel stabilator C_D at alpha = 60 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p70:    {value: 1.05, unit: "-", source: "GenHel stabilator C_D at alpha = 70 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p80:    {value: 1.161, unit: "-", source: "GenHel stabilator C_D at alpha = 80 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}
hs_tab_cd_p90:    {value: 1.2, unit: "-", source: "GenHel stabilator C_D at alpha = 90 deg, [JGH] H60_constants.jl CDTAIL[1,:] (re-read; = [REF] 5.7)"}

# ---------------------------------------------------------------- stabilator schedule, TM-85890 Fig. 10 ([REF] 5.5; [DDRL-H]; [JGH] stabSched.jl)
hs_sched_bias_deg: {value: 42.0, unit: deg, source: "TM-85890 Fig. 10 via [DDRL-H] and [JGH] stabSched.jl"}
hs_sched_q:     {value: 0.16, unit: deg/(deg/s), source: "TM-85890 Fig. 10 via [DDRL-H], [JGH]: pitch-rate gain"}
hs_sched_v0_kt: {value: 30.0, unit: kt, source: "TM-85890 Fig. 10: collective schedule starts at 30 kt (Pi50 = clip(V-30, 0, 50))"}
hs_sched_v_span_kt: {value: 50.0, unit: kt, source: "TM-85890 Fig. 10: Pi50 span"}
hs_sched_coll0: {value: 0.67, unit: deg/kt, source: "TM-85890 Fig. 10 via [DDRL-H], [JGH]"}
hs_sched_coll1: {value: 0.003286, unit: deg/(kt pct), source: "TM-85890 Fig. 10 via [DDRL-H], [JGH]"}
hs_sched_c1_ref_pct: {value: 70.0, unit: pct, source: "TM-85890 Fig. 10: C1 = clip(70 - coll%, 0, 20)"}
hs_sched_c1_span_pct: {value: 20.0, unit: pct, source: "TM-85890 Fig. 10"}
hs_sched_c2_ref_pct: {value: 50.0, unit: pct, source: "TM-85890 Fig. 10: C2 = clip(50 - coll%, 0, 50)"}
hs_sched_c2_span_pct: {value: 50.0, unit: pct, source: "TM-85890 Fig. 10"}
hs_sched_hi_gain: {value: -0.1119, unit: deg/kt, source: "TM-85890 Fig. 10 via [DDRL-H], [JGH]: high-speed term on clip(V-80, 0, 67)"}
hs_sched_hi_kt: {value: 80.0, unit: kt, source: "TM-85890 Fig. 10"}
hs_sched_hi_span_kt: {value: 67.0, unit: kt, source: "TM-85890 Fig. 10"}
hs_inc_min_deg: {value: -8.0, unit: deg, source: "TM-85890 Fig. 10 via [DDRL-H], [JGH]: position limit (+ trailing edge down)"}
hs_inc_max_deg: {value: 39.0, unit: deg, source: "TM-85890 Fig. 10 via [DDRL-H], [JGH]: position limit"}

# ---------------------------------------------------------------- cockpit controls, TM-85890 Tables 1-2 ([REF] 7; [DDRL-T] [controls])
collective_travel_in: {value: 10.0, unit: in, source: "[DDRL-T] travel_in collective (10 in = 100 %, used by the stabilator schedule); consistent with C5, C6 and the paper's theta0 range 13-29 deg"}
ck1:            {value: 0.04939, unit: rad/in, source: "TM-85890 Table 1 CK1 via [DDRL-T] longitudinal_rad_per_in"}
ck2:            {value: 0.02792, unit: rad/in, source: "TM-85890 Table 1 CK2 via [DDRL-T] lateral_rad_per_in"}
c5:             {value: 0.2286, unit: rad, source: "TM-85890 Table 1 C5 via [DDRL-T] collective_root_rad (root collective at full down)"}
c6:             {value: 0.02792, unit: rad/in, source: "TM-85890 Table 1 C6 via [DDRL-T] collective_rad_per_in"}
c7:             {value: 0.1743, unit: rad, source: "TM-85890 Table 1 C7 via [DDRL-T] pedal_zero_rad"}
c8:             {value: -0.07734, unit: rad/in, source: "TM-85890 Table 1 C8 via [DDRL-T] pedal_rad_per_in"}
mix_coll_long:  {value: 0.164, unit: in/in, source: "TM-85890 Table 2 via [DDRL-T] collective_to_longitudinal (forward-positive sense; TM -0.164 aft-positive)"}
mix_ped_long:   {value: 0.5746, unit: in/in, source: "TM-85890 Table 2 via [DDRL-T] pedal_to_longitudinal (forward-positive; TM -0.5746)"}
mix_coll_lat:   {value: -0.16, unit: in/in, source: "TM-85890 Table 2 via [DDRL-T] collective_to_lateral"}
mix_coll_ped:   {value: -0.2889, unit: in/in, source: "TM-85890 Table 2 via [DDRL-T] collective_to_pedal"}
xfeed_q_lat:    {value: 1.3, unit: in/(rad/s), source: "TM-85890 Table 2 via [DDRL-T] pitch_rate_to_lateral (sense in TM unconfirmed, [REF] 9.9)"}
xfeed_p_long:   {value: 0.88, unit: in/(rad/s), source: "TM-85890 Table 2 via [DDRL-T] roll_rate_to_longitudinal (forward-positive; sense unconfirmed)"}

# ---------------------------------------------------------------- pitch bias actuator, TM-85890 Fig. 11 ([REF] 7.3; [DDRL-H] pitch bias actuator channel)
pba_theta:      {value: -0.375, unit: pct/deg, source: "TM-85890 Fig. 11 via [DDRL-H]"}
pba_theta_lim_deg: {value: 20.0, unit: deg, source: "TM-85890 Fig. 11 via [DDRL-H]: pitch attitude clipped to +-20 deg"}
pba_q:          {value: -0.13125, unit: pct/(deg/s), source: "TM-85890 Fig. 11 via [DDRL-H]"}
pba_q_lim_dps:  {value: 34.5, unit: deg/s, source: "TM-85890 Fig. 11 via [DDRL-H]: pitch rate clipped to +-34.5 deg/s"}
pba_v:          {value: 0.0525, unit: pct/kt, source: "TM-85890 Fig. 11 via [DDRL-H]: on clip(V - 80, 0, 100)"}
pba_v0_kt:      {value: 80.0, unit: kt, source: "TM-85890 Fig. 11 via [DDRL-H]"}
pba_v_span_kt:  {value: 100.0, unit: kt, source: "TM-85890 Fig. 11 via [DDRL-H]"}
pba_bias_pct:   {value: -4.9, unit: pct, source: "TM-85890 Fig. 11 via [DDRL-H]"}
pba_lim_pct:    {value: 15.0, unit: pct, source: "TM-85890 Fig. 11 via [DDRL-H]: actuator authority +-15 %"}
pba_in_per_pct: {value: 0.1, unit: in/pct, source: "TM-85890 Fig. 11 via [DDRL-H] pba-in gain -0.1000122: 0.1 in of aft stick per % (applied as -0.1 in forward)"}

# ---------------------------------------------------------------- control limits on blade angles ([PAPER] Table 2; [REF] 7.5)
theta0_min_deg:   {value: 13.0, unit: deg, source: "paper Table 2 limits"}
theta0_max_deg:   {value: 29.0, unit: deg, source: "paper Table 2 limits"}
A1s_max_deg:      {value: 11.0, unit: deg, source: "paper Table 2 limits (+-)"}
B1s_max_deg:      {value: 17.7, unit: deg, source: "paper Table 2 limits (+-)"}
theta0TR_min_deg: {value: -12.0, unit: deg, source: "paper Table 2 limits"}
theta0TR_max_deg: {value: 32.0, unit: deg, source: "paper Table 2 limits"}

# ---------------------------------------------------------------- numerical regularization (not physical)
eps_speed:      {value: 0.01, unit: ft/s, source: "engineering choice: |x| -> sqrt(x^2 + eps^2) and speed floors in the fuselage and empennage angles, so gradients exist at exact hover"}
eps_inflow:     {value: 1.0e-8, unit: "-", source: "engineering choice: sqrt(mu^2 + lambda^2 + eps^2) in the Glauert inflow law (keeps it differentiable at lambda = mu = 0; relative effect < 1e-12 at UH-60 thrust)"}

# ---------------------------------------------------------------- engines, governor, drive train (system.engines.model: t700; docs/engines.md)
eng_count:      {value: 2.0, unit: "-", source: "two T700-GE-700 per UH-60A (Flightglobal, 'General Electric T700-701D trials get under way'; twinlift/data/ratings.yaml engines_hp)"}
eng_power_sl_hp: {value: 1560.0, unit: shp, source: "T700-GE-700 at sea level, standard day, about 1,560 shp per engine (Flightglobal: '1,160 kW (1,560 shp)'; Smithsonian NASM record of the XT700-GE-700: 1,565 shp); which rating (intermediate, maximum continuous) NOT verified; the same figure as ratings.yaml engines_hp / 2"}
eng_rho_sl:     {value: 0.0023769, unit: slug/ft^3, source: "standard sea-level density (US Standard Atmosphere 1976), the density eng_power_sl_hp is quoted at"}
eng_lapse_exponent: {value: 1.0, unit: "-", source: "engineering choice: power available P_SL (rho/rho_SL)^n with n = 1 (a turboshaft at its temperature limit passes a mass flow about proportional to the inlet density, so temperature and altitude enter through the density the mission states; no T700 deck was available)"}
eng_lag_s:      {value: 1.25, unit: s, source: "TM-85890 Table 3 via [DDRL-T] (coasho/DecisionDRLTest aircraft/uh60/uh60.toml [engine]: the engine's lag 1.25 s); transcription, not checked against the report"}
gov_kp:         {value: 3500.0, unit: hp/(rad/s), source: "TM-85890 Table 3 via [DDRL-T]: K_E = 1.75 hp per lb/h times the governor's K_g1 = 2000 lb/h per rad/s of rotor-speed error (proportional)"}
gov_ki:         {value: 4375.0, unit: hp/rad, source: "TM-85890 Table 3 via [DDRL-T]: K_E = 1.75 hp per lb/h times K_g2 = 2500 lb/h per rad (the integral of the rotor-speed error)"}
gov_kd:         {value: 875.0, unit: hp/(rad/s^2), source: "TM-85890 Table 3 via [DDRL-T]: K_E = 1.75 hp per lb/h times K_g3 = 500 lb/h per rad/s^2 (the rotor's acceleration)"}
gov_load_feedforward: {value: 1.0, unit: "-", source: "the fraction of the rotors' load (shaft power plus accessories) fed forward into the engines' demand: TM-85890's governor feeds the rotors' load forward ([DDRL-T] note on Table 3) and GenHel (TM-84281) demands fuel from the collective (load demand); 1 = the whole load; 0 = no anticipation, the integral state carries the load"}
gov_feedforward_lagged: {value: 0.0, unit: "-", source: "the form of the feed-forward: 0 = the load fed forward as it is and the engine's lag on the governor's correction only (TM-85890 Table 3's form as [DDRL-T] reads it: 'the engine's lag 1.25 s, on the governor's correction (the rotors' load is fed forward)'); 1 = the engine's lag on the whole demand (engineering alternative: the gas generator lagging whatever demands it; the paper's mission at m4 = 250 slug then droops 2.0 %, docs/engines.md)"}
drive_transmission_hp: {value: 2828.0, unit: shp, source: "the often-quoted UH-60A main transmission rating, NOT verified in a primary source (ratings.yaml transmission_hp); the governor's demand is held at or below it (engineering choice: a torque limiter at the rating)"}
drive_accessory_hp: {value: 50.0, unit: hp, source: "engineering choice: a constant load for generators, hydraulic pumps and gearbox losses (no UH-60A figure found; about 1.5 % of the loaded hover's power); 0 removes it"}
drive_inertia_factor: {value: 1.10, unit: "-", source: "engineering choice: the drive train's polar inertia about the main shaft is this factor times the main-rotor blades' b (I_beta + 2 e S_beta) (I_beta from mr_lock, S_beta mr_s_beta, e mr_hinge_offset: 6,830 slug ft^2); 10 % for hub, tail rotor and power turbines referred to rotor speed (no UH-60A figure found)"}
