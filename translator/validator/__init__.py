"""The validator: replaying a plan against the model, the third independent implementation of
docs/semantics.md (validate.py), and both planners run side by side (compare.py)."""
