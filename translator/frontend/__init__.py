"""The front end: HATP text (parser.py, grammar.lark) and HDDL (hddl.py) to the typed model
(translator/model.py), checked (checks.py) and loaded with `--costs` and `--task` (load.py).
Both planners, the validator and the presentation read only the model it returns."""
