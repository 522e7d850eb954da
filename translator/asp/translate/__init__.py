"""The ASP translator as a pipeline (see the stages' modules)."""
