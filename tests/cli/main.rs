//! Command-line tests: the `eyrie` binary's verbs (`bench`, `fk`/`ik`, `plan`, the container
//! command), their JSON, errors and exit status.

#[path = "../api_support/mod.rs"]
mod api_support;

mod bench_cli;
mod container_cmd;
mod kinematics_cli;
mod verbs;
