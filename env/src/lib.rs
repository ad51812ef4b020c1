//! synergrasp-env: the synergrasp world in MuJoCo.
pub mod quality;
