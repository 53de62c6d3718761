# A generic T54 sprinter: segment lengths from de Leva (1996) proportions of stature, mass inside the
# range measured in elite racers. Every number is marked with its source; "assumption" means that no
# source gives it for this athlete. See research notes (literature.md sec. 5c and 6).
name: T54 sprinter
source: >-
  Segment lengths: de Leva 1996 male proportions (upper arm 0.1618 h; forearm + half hand
  0.1545 h + 0.0495 h / 2 = 0.179 h) at an assumed stature of 1.78 m; torso: the paper's
  torso/stature ratio (550 mm / 1.75 m, an assumption) at 1.78 m; body mass 63 kg: assumption inside
  elite Chinese racers' 60.3 +- 4.6 kg; pushrim 370 mm: assumption inside the usual 0.35-0.41 m
  (a larger rim for acceleration); chair, joint limits, seat and environment: the paper's dataset
  (data/athletes/paper.yaml).
athlete:
  arm_length_mm: 288          # de Leva 1996: 0.1618 x 1778 mm
  forearm_length_mm: 319      # de Leva 1996: (0.1545 + 0.0495 / 2) x 1778 mm
  torso_length_mm: 559        # assumption: 550 mm x 1.78 / 1.75 (the paper's ratio)
  body_mass_kg: 63            # assumption: within 60.3 +- 4.6 kg (elite Chinese racers)
  height_m: 1.78              # assumption
  strength_scale: 1.0         # literature torque model unscaled
  sex: male                   # the source of the lengths: de Leva 1996's male proportions
  classification: T54          # recorded only; the model does not change with the class
  posture: kneeling           # assumption: the T54-style kneeling cage (the paper gives no posture)
chair:
  wheel_diameter_mm: 700      # WPA maximum, as in the paper
  pushrim_diameter_mm: 370    # assumption: inside 0.35-0.41 m (literature.md sec. 6)
  mass_kg: 9                  # assumption: modern racers 8-10 kg (literature.md sec. 6, unverified)
  wheelbase_mm: 1500          # assumption (the paper's dataset): rear axle to front-wheel contact, inside the 64-76 inch overall length of Invacare Top End's guide; wheelie check only
  centre_of_mass_ahead_mm: 250    # assumption (the paper's dataset): centre of mass of chair plus athlete, ahead of the rear axle; wheelie check only
  centre_of_mass_height_mm: 300   # assumption (the paper's dataset): that centre of mass above the ground; wheelie check only
  ground_clearance_mm: 60     # ASSUMPTION: lowest point of the cage floor above the ground; no measured racing-chair value found
limits:
  torso_deg: [20, 45]         # paper sec. 2.3
  shoulder_deg: [-30, 170]    # paper sec. 2.3
  elbow_deg: [20, 175]        # paper sec. 2.3
seat:
  shoulder_mm: [80, 332]      # paper sec. 3.1 (assumption for this athlete)
  pelvis_mm: [100, 50]        # paper sec. 3.2 (assumption for this athlete)
  torso_deg: 20               # the paper's dataset: the lower torso limit (paper sec. 2.3)
environment:
  rolling_coefficient: 0.008  # literature.md sec. 3 proposal
  drag_area_m2: 0.22          # literature.md sec. 4b proposal
  air_density_kg_m3: 1.205    # 760 Torr, 20 C
  rolling_coefficient_v2_s2_m2: 0   # no speed-dependent rolling term (a constant coefficient, literature.md sec. 3 proposal)
  gravity_m_s2: 9.81          # standard gravity, rounded
