"""Path-tracking engines shared by the SE(2) controller plugins."""
