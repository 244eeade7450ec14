//! Who may talk to the station, the way Jupyter guards its local server.
//!
//! The station drives a robot, so a web page on another origin must not reach it: any page
//! the user has open can make the browser send requests to `127.0.0.1`.
//!
//! - **Host**: a request whose `Host` header is not the station's own name (`127.0.0.1:PORT`,
//!   `localhost:PORT`, `[::1]:PORT`, or the address given to `--listen`) is refused with 403.
//!   This stops DNS rebinding: a hostile name that resolves to 127.0.0.1 still carries its
//!   own name in `Host`.
//! - **Origin**: a WebSocket upgrade whose `Origin` is not the station's own origin
//!   (`http://` and an allowed host) is refused with 403. Browsers always send `Origin` on a
//!   WebSocket; a client without one is a program on this machine, not a page, and is let
//!   through (as Jupyter does).
//! - **Token**: served beyond the loopback (`--listen ADDR`), every request needs the random
//!   token printed at start: in the URL once (`?token=...`), which sets a cookie
//!   (`HttpOnly`, `SameSite=Strict`), then the cookie. Without it: 403.

use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::net::SocketAddr;
use std::sync::Arc;

/// The cookie that carries the token.
pub const COOKIE: &str = "labyrint_token";

/// The station's rules for requests.
#[derive(Clone, Debug)]
pub struct Guard {
    /// `Host` values the station answers to; `None`: any (listening on every interface with
    /// a token: the token is the guard).
    hosts: Option<Vec<String>>,
    /// The token required of every request, if any.
    token: Option<String>,
}

impl Guard {
    /// The rules for a station listening on `addr`: loopback without a token, anything else
    /// with `token`.
    ///
    /// # Errors
    ///
    /// If `addr` is not a loopback address and no token is given.
    pub fn new(addr: SocketAddr, token: Option<String>) -> Result<Guard, String> {
        let port = addr.port();
        let ip = addr.ip();
        if !ip.is_loopback() && token.is_none() {
            return Err(format!("{addr}: serving beyond the loopback needs a token"));
        }
        let hosts = if ip.is_unspecified() {
            None
        } else {
            let mut h = vec![addr.to_string()];
            if ip.is_loopback() {
                for name in ["127.0.0.1", "localhost", "[::1]"] {
                    h.push(format!("{name}:{port}"));
                }
                if port == 80 {
                    h.extend(["127.0.0.1", "localhost", "[::1]"].map(String::from));
                }
            }
            h.sort();
            h.dedup();
            Some(h)
        };
        Ok(Guard { hosts, token })
    }

    /// A fresh random token: 128 bits from the operating system, in hex.
    ///
    /// # Errors
    ///
    /// If the operating system has no randomness to give.
    pub fn random_token() -> Result<String, String> {
        let mut b = [0u8; 16];
        getrandom::fill(&mut b).map_err(|e| format!("no random token: {e}"))?;
        Ok(b.iter().map(|x| format!("{x:02x}")).collect())
    }

    /// The token, if one is required.
    pub fn token(&self) -> Option<&str> {
        self.token.as_deref()
    }

    fn host_ok(&self, host: &str) -> bool {
        match &self.hosts {
            None => true,
            Some(h) => h.iter().any(|a| a.eq_ignore_ascii_case(host)),
        }
    }

    /// Whether a request with these headers and query may go on, and whether it showed the
    /// token in its URL (so that the answer should set the cookie). `Err` is the reason for
    /// the 403.
    pub fn check(
        &self,
        headers: &HeaderMap,
        query: Option<&str>,
        upgrade: bool,
    ) -> Result<bool, &'static str> {
        let host = headers
            .get(header::HOST)
            .and_then(|h| h.to_str().ok())
            .ok_or("no Host header")?;
        if !self.host_ok(host) {
            return Err("Host is not the station's own name");
        }
        if upgrade {
            if let Some(origin) = headers.get(header::ORIGIN) {
                let origin = origin.to_str().map_err(|_| "unreadable Origin")?;
                let own = origin
                    .strip_prefix("http://")
                    .is_some_and(|o| o.eq_ignore_ascii_case(host));
                if !own {
                    return Err("Origin is not the station's own origin");
                }
            }
        }
        let Some(token) = &self.token else {
            return Ok(false);
        };
        let in_url = query
            .into_iter()
            .flat_map(|q| q.split('&'))
            .any(|kv| kv.strip_prefix("token=").is_some_and(|t| same(t, token)));
        if in_url {
            return Ok(true);
        }
        let in_cookie = headers
            .get_all(header::COOKIE)
            .iter()
            .filter_map(|v| v.to_str().ok())
            .flat_map(|v| v.split(';'))
            .filter_map(|kv| kv.trim().strip_prefix(COOKIE)?.strip_prefix('='))
            .any(|t| same(t, token));
        if in_cookie {
            Ok(false)
        } else {
            Err("no valid token (open the URL printed at start)")
        }
    }
}

/// Compares without an early exit, so that timing does not tell how much of a guess is right.
fn same(a: &str, b: &str) -> bool {
    a.len() == b.len() && a.bytes().zip(b.bytes()).fold(0u8, |d, (x, y)| d | (x ^ y)) == 0
}

/// The middleware: every request through [`Guard::check`].
pub async fn layer(State(guard): State<Arc<Guard>>, req: Request, next: Next) -> Response {
    let upgrade = req
        .headers()
        .get(header::UPGRADE)
        .and_then(|u| u.to_str().ok())
        .is_some_and(|u| u.eq_ignore_ascii_case("websocket"));
    match guard.check(req.headers(), req.uri().query(), upgrade) {
        Ok(set_cookie) => {
            let mut res = next.run(req).await;
            if set_cookie {
                if let Some(t) = guard.token() {
                    let c = format!("{COOKIE}={t}; Path=/; HttpOnly; SameSite=Strict");
                    if let Ok(v) = HeaderValue::from_str(&c) {
                        res.headers_mut().insert(header::SET_COOKIE, v);
                    }
                }
            }
            res
        }
        Err(why) => (StatusCode::FORBIDDEN, format!("403 Forbidden: {why}\n")).into_response(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn headers(pairs: &[(&'static str, &str)]) -> HeaderMap {
        let mut h = HeaderMap::new();
        for (k, v) in pairs {
            h.append(*k, HeaderValue::from_str(v).unwrap());
        }
        h
    }

    #[test]
    fn loopback_answers_to_its_own_names_only() {
        let g = Guard::new("127.0.0.1:8018".parse().unwrap(), None).unwrap();
        for host in [
            "127.0.0.1:8018",
            "localhost:8018",
            "LOCALHOST:8018",
            "[::1]:8018",
        ] {
            assert_eq!(g.check(&headers(&[("host", host)]), None, false), Ok(false));
        }
        for host in [
            "evil.example:8018",
            "127.0.0.1:8019",
            "localhost",
            "127.0.0.1",
        ] {
            assert!(
                g.check(&headers(&[("host", host)]), None, false).is_err(),
                "{host}"
            );
        }
        assert!(g.check(&HeaderMap::new(), None, false).is_err());
    }

    #[test]
    fn a_websocket_from_another_origin_is_refused() {
        let g = Guard::new("127.0.0.1:8018".parse().unwrap(), None).unwrap();
        let own = headers(&[
            ("host", "127.0.0.1:8018"),
            ("origin", "http://127.0.0.1:8018"),
        ]);
        assert_eq!(g.check(&own, None, true), Ok(false));
        for origin in [
            "http://evil.example",
            "http://127.0.0.1:8019",
            "https://127.0.0.1:8018",
            "null",
            "http://127.0.0.1:8018.evil.example",
        ] {
            let h = headers(&[("host", "127.0.0.1:8018"), ("origin", origin)]);
            assert!(g.check(&h, None, true).is_err(), "{origin}");
        }
        // A program without a browser sends no Origin.
        assert!(g
            .check(&headers(&[("host", "localhost:8018")]), None, true)
            .is_ok());
    }

    #[test]
    fn beyond_the_loopback_the_token_is_required() {
        let addr = "0.0.0.0:8018".parse().unwrap();
        assert!(Guard::new(addr, None).is_err());
        let g = Guard::new(addr, Some("abc123".into())).unwrap();
        let h = headers(&[("host", "robot.local:8018")]);
        assert!(g.check(&h, None, false).is_err());
        assert!(g.check(&h, Some("token=abc124"), false).is_err());
        assert!(g.check(&h, Some("token=abc12"), false).is_err());
        assert_eq!(g.check(&h, Some("x=1&token=abc123"), false), Ok(true));
        let c = headers(&[
            ("host", "robot.local:8018"),
            ("cookie", "a=b; labyrint_token=abc123"),
        ]);
        assert_eq!(g.check(&c, None, false), Ok(false));
        let bad = headers(&[
            ("host", "robot.local:8018"),
            ("cookie", "labyrint_token=zzz"),
        ]);
        assert!(g.check(&bad, None, false).is_err());
        // A named address answers to that name only.
        let g = Guard::new("192.168.1.5:8018".parse().unwrap(), Some("t".into())).unwrap();
        let wrong = headers(&[
            ("host", "evil.example:8018"),
            ("cookie", "labyrint_token=t"),
        ]);
        assert!(g.check(&wrong, None, false).is_err());
        let right = headers(&[("host", "192.168.1.5:8018"), ("cookie", "labyrint_token=t")]);
        assert!(g.check(&right, None, false).is_ok());
    }
}
