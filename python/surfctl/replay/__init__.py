"""The 3-D browser replay: the scene's description and the self-contained page."""
