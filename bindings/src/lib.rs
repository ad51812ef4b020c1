//! synergrasp-py: the pyo3 layer over `synergrasp-env`. Built out by the Python bindings issue;
//! until then the crate only holds the place the workspace layout gives it.
