//! Cross-crate integration tests of synergrasp live in `tests/tests/`; this library is empty.
