"""The active-control study: settings, the Ritz basis, damping table, controllability,
responses, the detuned case, the comparison of laws and the plant export."""
