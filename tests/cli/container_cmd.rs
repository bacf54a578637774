//! Runs the binary exactly as the container image would: the Dockerfile's `ENV`, `CMD` and
//! `HEALTHCHECK` are parsed from `docker/Dockerfile` (so they cannot drift), with an otherwise
//! empty environment; only the port in `EYRIE_BIND` is swapped for a free one. The service must
//! come up healthy, as judged by the image's own health-check command, and stop cleanly on the
//! image's `STOPSIGNAL`.

use std::net::TcpListener;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};

const DOCKERFILE: &str = include_str!("../../docker/Dockerfile");
const COMPOSE: &str = include_str!("../../docker/compose.yaml");

/// The image's instructions that decide how the process runs.
struct Image {
    env: Vec<(String, String)>,
    cmd: Vec<String>,
    healthcheck: Vec<String>,
    stop_signal: String,
    exposed: u16,
}

/// The JSON array at the end of an exec-form instruction line.
fn exec_form(line: &str) -> Vec<String> {
    let start = line.find('[').unwrap_or_else(|| panic!("not exec form: {line}"));
    serde_json::from_str(&line[start..]).unwrap_or_else(|e| panic!("bad exec form {line}: {e}"))
}

/// Parses the runtime stage (the last `FROM`) of the Dockerfile.
fn image() -> Image {
    let runtime = DOCKERFILE.rsplit_once("\nFROM ").expect("a multi-stage Dockerfile").1;
    let mut image =
        Image { env: Vec::new(), cmd: Vec::new(), healthcheck: Vec::new(), stop_signal: String::new(), exposed: 0 };
    for line in runtime.lines().map(str::trim) {
        if let Some(rest) = line.strip_prefix("ENV ") {
            for pair in rest.split_whitespace() {
                let (k, v) = pair.split_once('=').unwrap_or_else(|| panic!("ENV key=value expected: {pair}"));
                image.env.push((k.to_owned(), v.to_owned()));
            }
        } else if line.starts_with("CMD ") {
            image.cmd = exec_form(line);
        } else if let Some(rest) = line.strip_prefix("HEALTHCHECK ") {
            let cmd = rest.split_once("CMD ").expect("HEALTHCHECK ... CMD [...]").1;
            image.healthcheck = exec_form(cmd);
        } else if let Some(rest) = line.strip_prefix("STOPSIGNAL ") {
            image.stop_signal = rest.to_owned();
        } else if let Some(rest) = line.strip_prefix("EXPOSE ") {
            image.exposed = rest.trim().parse().expect("EXPOSE port");
        }
    }
    image
}

/// The image's environment with the port of `EYRIE_BIND` replaced by `port`.
fn environment(image: &Image, port: u16) -> Vec<(String, String)> {
    let mut env = image.env.clone();
    for (k, v) in &mut env {
        if k == "EYRIE_BIND" {
            let host = v.rsplit_once(':').expect("EYRIE_BIND is host:port").0.to_owned();
            *v = format!("{host}:{port}");
        }
    }
    env
}

/// A command for the exec-form `argv`, with the binary for `argv[0] == "eyrie"` and only `env`.
fn command(argv: &[String], env: &[(String, String)]) -> Command {
    assert_eq!(argv.first().map(String::as_str), Some("eyrie"), "the image runs the eyrie binary");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_eyrie"));
    cmd.args(&argv[1..]).env_clear().envs(env.iter().map(|(k, v)| (k, v)));
    cmd
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0").expect("bind").local_addr().expect("addr").port()
}

fn wait_with_timeout(child: &mut Child, timeout: Duration) -> Option<ExitStatus> {
    let deadline = Instant::now() + timeout;
    while Instant::now() < deadline {
        if let Ok(Some(status)) = child.try_wait() {
            return Some(status);
        }
        sleep(Duration::from_millis(50));
    }
    None
}

/// Kills the server if the test fails half-way.
struct Guard(Child);

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn the_dockerfile_binds_all_interfaces_on_the_exposed_port_and_compose_agrees() {
    let image = image();
    let bind = image.env.iter().find(|(k, _)| k == "EYRIE_BIND").map(|(_, v)| v.as_str());
    assert_eq!(bind, Some(format!("0.0.0.0:{}", image.exposed)).as_deref());
    assert_eq!(image.cmd, ["eyrie", "serve"]);
    assert_eq!(image.healthcheck[..2], ["eyrie", "healthcheck"]);
    assert_eq!(image.stop_signal, "SIGTERM");
    assert!(COMPOSE.contains(r#"test: ["CMD", "eyrie", "healthcheck"]"#), "compose uses the image's health check");
    assert!(COMPOSE.contains(&format!("\"{0}:{0}\"", image.exposed)), "compose publishes the exposed port");
}

#[test]
fn the_image_command_comes_up_healthy_and_stops_cleanly_on_sigterm() {
    let image = image();
    let env = environment(&image, free_port());

    // Before the server runs, the health check must fail with exit code 1.
    let down = command(&image.healthcheck, &env).output().expect("run healthcheck");
    assert_eq!(down.status.code(), Some(1), "healthcheck on a closed port: {down:?}");

    let child = command(&image.cmd, &env).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().expect("spawn serve");
    let mut server = Guard(child);
    let deadline = Instant::now() + Duration::from_secs(30);
    let healthy = loop {
        if let Ok(Some(status)) = server.0.try_wait() {
            panic!("the server exited before it was healthy: {status}");
        }
        let check = command(&image.healthcheck, &env).output().expect("run healthcheck");
        if check.status.success() {
            break true;
        }
        if Instant::now() > deadline {
            break false;
        }
        sleep(Duration::from_millis(200));
    };
    assert!(healthy, "no healthy answer within 30 s");

    let signal = image.stop_signal.trim_start_matches("SIG");
    let pid = server.0.id().to_string();
    let sent = Command::new("kill").args(["-s", signal, &pid]).status().expect("run kill");
    assert!(sent.success(), "kill -s {signal} {pid}");
    let status = wait_with_timeout(&mut server.0, Duration::from_secs(15)).expect("the server stops within 15 s");
    assert!(status.success(), "a clean stop exits 0, got {status}");
}
