"""The front end: HATP text (parser.py, grammar.lark, the parse tree to the model in
hatp_builder.py) and HDDL (hddl.py, reading in stages: hddl_sexp.py, hddl_declarations.py,
hddl_formulas.py, hddl_walks.py) to the typed model (translator/model.py), checked (checks.py,
type_checks.py, beliefs.py) and loaded with `--costs` and `--task` (load.py). Both planners,
the validator and the presentation read only the model it returns."""
