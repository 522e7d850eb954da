"""What a user reads: the text table and the IPC HDDL plan (output.py), the streams picture
(render.py) and the summary `hatp check` prints (summary.py)."""
