# The default parameter set: every number from the literature (research/literature.md), no fitting.
name: literature
description: Literature values only; interpretation choices documented in the book's methods page.
strength_model: anderson      # Anderson et al. 2007 form, gymnast coefficients (RBDL, literature.md 1e)
velocity_factor: hill         # used by strength_model: separable only
sign_rule: concentric         # each joint gives its maximal torque along its motion
inc_form: atan2               # the Annex's arctan(Y/X) is wrong by pi behind the axle
torso_rule: cycle             # sprint: one torso angle per push cycle
start_rule: static            # sprint: first cycle from rest at uniform acceleration
velocity_scale: 1.0
# Push-recovery ("cycle") model (rcmodel.model.pushcycle). Certainty codes of the research notes:
# A = read in an abstract, D = derived from cited numbers, ASSUMPTION = no source value.
push_arms: 2                         # both arms push in racing (the paper model is one arm's W)
hand_contact: grip                    # the hand only pushes; friction carries F_t
grip_coefficient: 1.5                 # ASSUMPTION: no racing-glove value; skin on a grab rail 1.72 +- 0.16 dry, 1.42 +- 0.16 wet (Ergonomics 45:717, doi:10.1080/00140130210159247; A)
out_of_plane_factor: 1.0              # off: Chenier et al. 2021 (Med Eng Phys 87:30) give 3-D forces but no out-of-plane share
wheel_inertia_kg_m2: 0.065            # ASSUMPTION per rear wheel: no racing value found; data/sources/literature.md proposes 0.06-0.07 [UNVERIFIED] for two light wheels (an everyday wheel: 0.1395 kg m2, open-source OCP code listed there)
recovery_shoulder_speed_deg_s: 506.3  # peak shoulder angular velocity in recovery, elite Chinese racers at maximal speed (A)
recovery_elbow_speed_deg_s: 465.6     # peak elbow angular velocity in recovery, same source (A)
recovery_profile_factor: 1.875        # minimum-jerk peak/mean speed, Flash & Hogan 1985 J Neurosci 5:1688
recovery_min_s: 0.0                   # optional user floor on the recovery time: off (the old default 0.15 s was an ASSUMPTION)
contact_rule: optimal                 # catch and release for the highest mean speed
recovery_rule: dynamics               # the arm's minimum-time recovery: de Leva 1996 inertia, the push's maximal joint torques (rcmodel.model.push.recovery)
seat_constraint: none                 # ASSUMPTION switch: wheel_top = shoulder no lower than the wheel top
drag_posture: frontal_area           # posture seat search: C_dA +30 % from trunk down to up (MacLeish et al. 1993, JRRD 30(2):233, A), anchored at the athlete file's drag area; forte_range: 0.24-0.41 m2 (Forte et al. 2018 CFD, A); fixed: the file's value
overrides: {}
