"""Verification: exact and reference solutions, error measures and the verification cases."""
