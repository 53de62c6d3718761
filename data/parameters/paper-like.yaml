# Written by `rcmodel calibrate --search` (rcmodel.studies.combined): do not edit by hand.
# provenance: the choices, the score, the fitted values and the command.
name: paper-like
description: 'the combination of interpretation choices that reproduces the most of
  the paper''s numbers (elbow limit: cut 84 deg; arctan: literal; sign rule: concentric,
  rim reversed; sprint torso: per step), recalibrated on its three speed/time targets'
strength_model: anderson
velocity_factor: hill
sign_rule: concentric
inc_form: literal
torso_rule: step
start_rule: static
velocity_scale: 0.718615
push_direction: increasing
velocity_hold_deg_s: null
energy_per: revolution
arms: one
shoulder_x: forward
alpha_label: ours
push_arms: 2
hand_contact: grip
grip_coefficient: 1.5
out_of_plane_factor: 1.0
wheel_inertia_kg_m2: 0.065
recovery_shoulder_speed_deg_s: 506.3
recovery_elbow_speed_deg_s: 465.6
recovery_profile_factor: 1.875
recovery_min_s: 0.0
contact_rule: optimal
recovery_rule: dynamics
seat_constraint: none
overrides:
  limits.elbow_deg:
  - 84.0
  - 175.0
  athlete.strength_scale: 0.578216
  environment.drag_area_m2: 0.147909
  environment.rolling_coefficient: 0.004936
provenance:
  fitted_to:
    v_max_at_80_332:
      paper: 8.88
      unit: m/s
      model: 8.873126
      relative_residual: -0.000774
      what: long-distance v_max at the paper's optimum shoulder (80, 332) mm
    t_100m_at_100_50:
      paper: 21.21
      unit: s
      model: 21.257528
      relative_residual: 0.002241
      what: sprint 100 m time at the paper's first pelvis (100, 50) mm
    t_100m_at_optimum:
      paper: 14.35
      unit: s
      model: 14.307753
      relative_residual: -0.002944
      what: sprint 100 m time at the model's own optimum pelvis (50 then 10 mm grid)
  fitted:
    athlete.strength_scale: 0.578216
    velocity_scale: 0.718615
    environment.drag_area_m2: 0.147909
    environment.rolling_coefficient: 0.004936
  starting_values:
    athlete.strength_scale: 1.0
    velocity_scale: 1.0
    environment.drag_area_m2: 0.22
    environment.rolling_coefficient: 0.008
  bounds:
    athlete.strength_scale:
    - 0.3
    - 3.0
    velocity_scale:
    - 0.3
    - 3.0
    environment.drag_area_m2:
    - 0.1
    - 0.6
    environment.rolling_coefficient:
    - 0.002
    - 0.03
  method: 'scipy.optimize.least_squares (trf, bounded), relative residuals; stopped:
    every target within 0.25 x its tolerance'
  tolerances:
    v_max_at_80_332: 0.02
    t_100m_at_100_50: 0.02
    t_100m_at_optimum: 0.03
  command: rcmodel calibrate --search --search-top 5
  athlete: Paper test subject
  base_params: 'elbow limit: cut 84 deg; arctan: literal; sign rule: concentric, rim
    reversed; sprint torso: per step'
  search: rcmodel.studies.combined.search; every stage in data/reference/combined_search.json
  score: 8 of 11 compared numbers within tolerance
  reproduced:
  - long_fine_v_max_m_s
  - long_fine_y_mm
  - long_v_max_at_paper_optimum_m_s
  - contact_start_deg
  - contact_end_deg
  - sprint_start_t_100m_s
  - sprint_opt_t_100m_s
  - sprint_opt_x_mm
  missed:
  - long_fine_x_mm
  - sprint_start_v_max_m_s
  - sprint_opt_y_mm
  choices:
    elbow limit:
      option: cut 84 deg
      what: an unstated cut gamma >= 84 deg (the contact window check of the reproduction
        page)
      explains: best shoulder Y [mm]; contact to [deg]; best v_max [m/s]
    arctan:
      option: literal
      what: 'the Annex''s arctan(Y/X): no reach behind the axle, so the box starts
        at X = 0'
      explains: best shoulder Y [mm]
    sign rule:
      option: concentric, rim reversed
      what: the hand moves towards increasing alpha
      explains: no screened number alone
    sprint torso:
      option: per step
      what: the best torso angle at every 1 deg step
      explains: best pelvis X [mm]
