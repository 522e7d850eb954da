"""The planning service, `hatp serve` (docs/service.md): the loaded domains served as JSON
over HTTP. `app` is the HTTP side (FastAPI, in the server process), `worker` the planning
side (worker processes with warm programs), `request` the requests' reading and checking."""
