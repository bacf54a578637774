//! `eyrie healthcheck`: one blocking HTTP/1.1 `GET` of the service's health endpoint, for
//! container health checks in images that have no curl. Exit 0 when the answer is `200`, 1
//! otherwise (refused, timed out, another status), with the API's error object on stderr
//! (`OVERLOADED`: the service is not available).

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::process::ExitCode;
use std::time::Duration;

use super::error::CliError;
use crate::error_code::ErrorCode;

/// The address `eyrie serve` binds by default, and so the one checked when nothing is set.
const DEFAULT_BIND: &str = "127.0.0.1:8080";
/// The health endpoint's path.
const HEALTH_PATH: &str = "/healthz";
/// Most bytes of the answer read (the status line and headers are all that matter).
const MAX_ANSWER_BYTES: u64 = 64 * 1024;

/// Arguments of `eyrie healthcheck`.
#[derive(Debug, clap::Args)]
pub struct HealthcheckArgs {
    /// The URL to check (`http://host:port/path`); defaults to `/healthz` on the address in
    /// `EYRIE_BIND`, with an unspecified address (0.0.0.0, [::]) mapped to loopback.
    #[arg(long, env = "EYRIE_HEALTHCHECK_URL")]
    pub url: Option<String>,
    /// The address the service binds (host:port); read to derive the URL.
    #[arg(long, env = "EYRIE_BIND", default_value = DEFAULT_BIND)]
    pub bind: String,
    /// Connect, write and read timeout each (ms).
    #[arg(long, default_value_t = 2000)]
    pub timeout_ms: u64,
}

/// Runs `eyrie healthcheck`.
pub fn run(args: &HealthcheckArgs) -> ExitCode {
    let url = args.url.clone().unwrap_or_else(|| url_for_bind(&args.bind));
    let timeout = Duration::from_millis(args.timeout_ms.max(1));
    match check(&url, timeout) {
        Ok(()) => ExitCode::SUCCESS,
        // Exit 1, not 2: container runtimes read 1 as "unhealthy" (2 is reserved).
        Err(reason) => CliError::new(ErrorCode::Overloaded, format!("{url}: {reason}")).with_exit(1).report(),
    }
}

/// The health URL for a bind address: `0.0.0.0:P` → `http://127.0.0.1:P/healthz`,
/// `[::]:P` → `http://[::1]:P/healthz`, anything else kept as given.
pub fn url_for_bind(bind: &str) -> String {
    let host_port = match bind.parse::<SocketAddr>() {
        Ok(SocketAddr::V4(a)) if a.ip().is_unspecified() => format!("127.0.0.1:{}", a.port()),
        Ok(SocketAddr::V6(a)) if a.ip().is_unspecified() => format!("[::1]:{}", a.port()),
        _ => bind.to_owned(),
    };
    format!("http://{host_port}{HEALTH_PATH}")
}

/// Splits `http://host:port/path` into (`host:port`, `/path`); the port defaults to 80.
fn split_url(url: &str) -> Result<(String, String), String> {
    let rest = url.strip_prefix("http://").ok_or_else(|| "only http:// URLs are supported".to_owned())?;
    let (authority, path) = match rest.find('/') {
        Some(i) => (&rest[..i], &rest[i..]),
        None => (rest, "/"),
    };
    if authority.is_empty() {
        return Err("the URL has no host".to_owned());
    }
    let has_port = match authority.rfind(']') {
        Some(close) => authority[close..].contains(':'),
        None => authority.contains(':'),
    };
    let authority = if has_port { authority.to_owned() } else { format!("{authority}:80") };
    Ok((authority, path.to_owned()))
}

/// GETs `url` and succeeds on status 200.
fn check(url: &str, timeout: Duration) -> Result<(), String> {
    let (authority, path) = split_url(url)?;
    let addrs: Vec<SocketAddr> =
        authority.to_socket_addrs().map_err(|e| format!("cannot resolve {authority}: {e}"))?.collect();
    let mut last_error = format!("{authority} resolves to no address");
    for addr in addrs {
        match TcpStream::connect_timeout(&addr, timeout) {
            Ok(stream) => return get_status(stream, &authority, &path, timeout),
            Err(e) => last_error = format!("cannot connect to {addr}: {e}"),
        }
    }
    Err(last_error)
}

/// Sends the request on `stream` and checks the status line of the answer.
fn get_status(mut stream: TcpStream, authority: &str, path: &str, timeout: Duration) -> Result<(), String> {
    stream.set_read_timeout(Some(timeout)).map_err(|e| e.to_string())?;
    stream.set_write_timeout(Some(timeout)).map_err(|e| e.to_string())?;
    let request = format!(
        "GET {path} HTTP/1.1\r\nHost: {authority}\r\nUser-Agent: eyrie-healthcheck\r\nConnection: close\r\n\r\n"
    );
    stream.write_all(request.as_bytes()).map_err(|e| format!("cannot send the request: {e}"))?;
    let mut answer = Vec::new();
    let read = stream.take(MAX_ANSWER_BYTES).read_to_end(&mut answer);
    if answer.is_empty() {
        return Err(match read {
            Err(e) => format!("no answer: {e}"),
            Ok(_) => "the connection closed without an answer".to_owned(),
        });
    }
    let text = String::from_utf8_lossy(&answer);
    let status_line = text.lines().next().unwrap_or_default();
    match status_line.split_whitespace().nth(1) {
        Some("200") => Ok(()),
        Some(code) => Err(format!("status {code}, not 200")),
        None => Err(format!("not an HTTP answer: {status_line:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unspecified_bind_addresses_map_to_loopback() {
        assert_eq!(url_for_bind("0.0.0.0:8080"), "http://127.0.0.1:8080/healthz");
        assert_eq!(url_for_bind("[::]:9000"), "http://[::1]:9000/healthz");
        assert_eq!(url_for_bind("10.1.2.3:81"), "http://10.1.2.3:81/healthz");
        assert_eq!(url_for_bind("localhost:81"), "http://localhost:81/healthz");
    }

    #[test]
    fn urls_split_into_authority_and_path() {
        assert_eq!(
            split_url("http://127.0.0.1:8080/healthz"),
            Ok(("127.0.0.1:8080".to_owned(), "/healthz".to_owned()))
        );
        assert_eq!(split_url("http://example"), Ok(("example:80".to_owned(), "/".to_owned())));
        assert_eq!(split_url("http://[::1]/x"), Ok(("[::1]:80".to_owned(), "/x".to_owned())));
        assert!(split_url("https://example/").is_err());
        assert!(split_url("http:///x").is_err());
    }

    #[test]
    fn a_closed_port_is_unhealthy() {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
        let addr = listener.local_addr().expect("addr");
        drop(listener);
        assert!(check(&format!("http://{addr}/healthz"), Duration::from_millis(500)).is_err());
    }

    #[test]
    fn status_200_is_healthy_and_503_is_not() {
        for (status, healthy) in [("200 OK", true), ("503 Service Unavailable", false)] {
            let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
            let addr = listener.local_addr().expect("addr");
            let server = std::thread::spawn(move || {
                let (mut conn, _) = listener.accept().expect("accept");
                let mut buf = [0u8; 1024];
                let n = conn.read(&mut buf).expect("read");
                let head = String::from_utf8_lossy(&buf[..n]).into_owned();
                let answer = format!("HTTP/1.1 {status}\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
                conn.write_all(answer.as_bytes()).expect("write");
                head
            });
            let result = check(&format!("http://{addr}/healthz"), Duration::from_secs(2));
            let head = server.join().expect("server thread");
            assert!(head.starts_with("GET /healthz HTTP/1.1\r\n"), "{head}");
            assert_eq!(result.is_ok(), healthy, "{status}: {result:?}");
        }
    }
}
