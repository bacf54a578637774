//! Command-line tests: the `eyrie` binary's verbs (`bench`, `fk`/`ik`, the container command).

mod bench_cli;
mod container_cmd;
mod kinematics_cli;
