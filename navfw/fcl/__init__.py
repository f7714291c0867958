"""FCL-backed geometric worlds: the shared engine behind scene and hw0-fcl."""
