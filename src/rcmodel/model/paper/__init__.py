"""The paper's model family (Loiseau et al. 2022).

The energy of one wheel revolution (the cycle), the long-distance and the sprint models.
"""
