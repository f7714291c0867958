"""navfw's own kinodynamic (control-space) planning engines."""
