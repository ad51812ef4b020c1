//! Development tools of synergrasp; the programs are the examples in `tools/examples/` (see `tools/README.md`).
