"""The weakly supervised CCG semantic parser (Williams et al., ICRA 2018; dissertation ch. 6)."""
