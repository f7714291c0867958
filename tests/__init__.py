"""navfw test suite."""
