//! Grasp quality (placeholder).
