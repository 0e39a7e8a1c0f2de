"""Fuzzy reinforcement learning: the GARIC-style actor (ASN), critic (AEN) and trainer."""
