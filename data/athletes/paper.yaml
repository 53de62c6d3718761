# The paper's test dataset (Loiseau et al. 2022, sec. 2.3): anthropometry of one of the authors and an
# existing racing chair. Mass, height, chair mass and the environment are not given by the paper; the
# values below are the literature proposal of research/literature.md (see the book's methods page).
name: Paper test subject
source: Loiseau et al. 2022, sec. 2.3 (lengths, wheel, pushrim, joint limits); literature.md proposal (masses, height, resistance)
athlete:
  arm_length_mm: 250          # paper sec. 2.3
  forearm_length_mm: 300      # paper sec. 2.3
  torso_length_mm: 550        # paper sec. 2.3
  body_mass_kg: 60            # elite Chinese racers 60.3 +- 4.6 kg (literature.md sec. 5c)
  height_m: 1.75              # assumption (literature.md proposal)
  strength_scale: 1.0
  posture: kneeling           # assumption: the T54-style kneeling cage (the paper gives no posture)
chair:
  wheel_diameter_mm: 700      # paper sec. 2.3 (the WPA maximum)
  pushrim_diameter_mm: 350    # paper sec. 2.3
  mass_kg: 9                  # assumption: modern racers 8-10 kg (literature.md sec. 6, unverified)
  wheelbase_mm: 1500          # assumption: rear axle to front-wheel contact, inside the 64-76 inch overall length of Invacare Top End's guide; wheelie check only
  centre_of_mass_ahead_mm: 250    # assumption: centre of mass of chair plus athlete, ahead of the rear axle; wheelie check only
  centre_of_mass_height_mm: 300   # assumption: that centre of mass above the ground; wheelie check only
  ground_clearance_mm: 60     # ASSUMPTION: lowest point of the cage floor above the ground; no measured racing-chair value found
limits:
  torso_deg: [20, 45]         # paper sec. 2.3 (beta)
  shoulder_deg: [-30, 170]    # paper sec. 2.3 (delta)
  elbow_deg: [20, 175]        # paper sec. 2.3 (interior elbow angle)
seat:
  shoulder_mm: [80, 332]      # paper sec. 3.1, the long-distance optimum
  pelvis_mm: [100, 50]        # paper sec. 3.2, the sprint model's first position
  torso_deg: 20               # long-distance trunk angle: the lower torso limit (paper sec. 2.3); it gives contact from 65 deg (paper: 70 deg, see the workspace page)
environment:
  rolling_coefficient: 0.008  # literature.md sec. 3 proposal (range 0.005-0.012)
  drag_area_m2: 0.22          # literature.md sec. 4b: between 0.155 (tuck) and 0.32 (trunk up)
  air_density_kg_m3: 1.205    # 760 Torr, 20 C (Samozino et al. 2016 formula)
  rolling_coefficient_v2_s2_m2: 0   # no speed-dependent rolling term (a constant coefficient, literature.md sec. 3 proposal)
  gravity_m_s2: 9.81          # standard gravity, rounded
