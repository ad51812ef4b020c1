//! synergrasp-policies: the `Policy` trait, scripted and learned policies, rollouts and
//! ablations. Filled in by the GraspEnv and demonstration issues.
