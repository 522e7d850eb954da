"""The caches' storage: one private directory per user (private_dir.py) and the bound on the
files kept in it (files.py)."""
